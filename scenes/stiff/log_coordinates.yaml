# Coordinates spread over 1e-8 to 1e8: a tiny cube near the origin and a huge one far away.
prototypes:
  tiny:
    vertices: [[-1e-8, -1e-8, -1e-8], [1e-8, -1e-8, -1e-8], [1e-8, 1e-8, -1e-8], [-1e-8, 1e-8, -1e-8],
               [-1e-8, -1e-8, 1e-8], [1e-8, -1e-8, 1e-8], [1e-8, 1e-8, 1e-8], [-1e-8, 1e-8, 1e-8]]
    faces: [[4, 5, 6, 7], [0, 3, 2, 1], [1, 2, 6, 5], [0, 4, 7, 3], [2, 3, 7, 6], [0, 1, 5, 4]]
  huge:
    vertices: [[-1e7, -1e7, -1e7], [1e7, -1e7, -1e7], [1e7, 1e7, -1e7], [-1e7, 1e7, -1e7],
               [-1e7, -1e7, 1e7], [1e7, -1e7, 1e7], [1e7, 1e7, 1e7], [-1e7, 1e7, 1e7]]
    faces: [[4, 5, 6, 7], [0, 3, 2, 1], [1, 2, 6, 5], [0, 4, 7, 3], [2, 3, 7, 6], [0, 1, 5, 4]]
objects:
  - {prototype: tiny, position: [0, 0, 5e-8]}
  - {prototype: huge, position: [3e8, 0, 1e8]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [3e8, 0, 0], direction: [0, 0, 1]}
