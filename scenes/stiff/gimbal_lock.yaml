# Gimbal lock: at theta = 90 degrees only gamma - psi matters, so (30, 90, 10) and
# (50, 90, 30) are the same pose; a 1 x 2 x 3 box (not symmetric) at two places, seen by the
# same relative rays, must give the same faces and t.
prototypes:
  box:
    vertices: [[-0.5, -1, -1.5], [0.5, -1, -1.5], [0.5, 1, -1.5], [-0.5, 1, -1.5],
               [-0.5, -1, 1.5], [0.5, -1, 1.5], [0.5, 1, 1.5], [-0.5, 1, 1.5]]
    faces: [[4, 5, 6, 7], [0, 3, 2, 1], [1, 2, 6, 5], [0, 4, 7, 3], [2, 3, 7, 6], [0, 1, 5, 4]]
objects:
  - {prototype: box, position: [0, 0, 10], angles: [30, 90, 10]}
  - {prototype: box, position: [100, 0, 10], angles: [50, 90, 30]}
rays:
  - {origin: [0.2, 0.1, 0], direction: [0, 0, 1]}
  - {origin: [100.2, 0.1, 0], direction: [0, 0, 1]}
  - {origin: [-5, 0.3, 10.2], direction: [1, 0, 0.01]}
  - {origin: [95, 0.3, 10.2], direction: [1, 0, 0.01]}
