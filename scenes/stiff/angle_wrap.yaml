# Angle wrap: 0, 360 and 720 are one pose, -180 and 180 another; a 1 x 2 x 3 box at four
# places, the same relative ray each.
prototypes:
  box:
    vertices: [[-0.5, -1, -1.5], [0.5, -1, -1.5], [0.5, 1, -1.5], [-0.5, 1, -1.5],
               [-0.5, -1, 1.5], [0.5, -1, 1.5], [0.5, 1, 1.5], [-0.5, 1, 1.5]]
    faces: [[4, 5, 6, 7], [0, 3, 2, 1], [1, 2, 6, 5], [0, 4, 7, 3], [2, 3, 7, 6], [0, 1, 5, 4]]
objects:
  - {prototype: box, position: [0, 0, 10], angles: [0, 0, 0]}
  - {prototype: box, position: [10, 0, 10], angles: [360, 720, -360]}
  - {prototype: box, position: [20, 0, 10], angles: [-180, 0, 180]}
  - {prototype: box, position: [30, 0, 10], angles: [180, 360, -180]}
rays:
  - {origin: [0.2, 0.7, 0], direction: [0.01, 0, 1]}
  - {origin: [10.2, 0.7, 0], direction: [0.01, 0, 1]}
  - {origin: [20.2, 0.7, 0], direction: [0.01, 0, 1]}
  - {origin: [30.2, 0.7, 0], direction: [0.01, 0, 1]}
