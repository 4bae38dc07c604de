# Hand-checked scene: three axis-aligned cubes of side 2 on the z axis: object 0 (A) spans
# z in [9, 11], object 1 (B) z in [6, 8], object 2 (C) z in [-6, -4]; all span x, y in [-1, 1].
# The nearest crossed object wins whatever its index. Expected results: nearest.expected.csv.
#   ray 0: origin along +z: B at t = 6 (face 1, -z) beats A at t = 9; C is behind: hits 2.
#   ray 1: from z = 20 along -z: A's +z face at t = 9, B at 12, C at 24: A, face 0, hits 3.
#   ray 2: from z = -10 along +z: C at t = 4, B at 16, A at 19: C, face 1, hits 3.
#   ray 3: from (5, 5, 0) along +z: misses everything.
#   ray 4: from z = 8.5 (between B and A) along +z: A at t = 0.5; B is behind: hits 1.
#   ray 5: origin inside A going +z: A is not a hit (inside) and B, C are behind: miss.
#   ray 6: origin inside B going +z: B is not a hit; A ahead at t = 1.5: hits 1.
#   ray 7: origin on B's -z face (z = 6) going +z: t_in = 0 >= 0, a hit at t = 0; A at t = 3.
prototypes:
  cube:
    vertices: [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
               [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]]
    faces:
      - [4, 5, 6, 7]   # face 0 (+z)
      - [0, 3, 2, 1]   # face 1 (-z)
      - [1, 2, 6, 5]   # face 2 (+x)
      - [0, 4, 7, 3]   # face 3 (-x)
      - [2, 3, 7, 6]   # face 4 (+y)
      - [0, 1, 5, 4]   # face 5 (-y)
objects:
  - {prototype: cube, position: [0, 0, 10]}   # 0: A
  - {prototype: cube, position: [0, 0, 7]}    # 1: B
  - {prototype: cube, position: [0, 0, -5]}   # 2: C
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}     # 0
  - {origin: [0, 0, 20], direction: [0, 0, -1]}   # 1
  - {origin: [0, 0, -10], direction: [0, 0, 1]}   # 2
  - {origin: [5, 5, 0], direction: [0, 0, 1]}     # 3
  - {origin: [0, 0, 8.5], direction: [0, 0, 1]}   # 4
  - {origin: [0, 0, 10], direction: [0, 0, 1]}    # 5
  - {origin: [0, 0, 7.5], direction: [0, 0, 1]}   # 6
  - {origin: [0, 0, 6], direction: [0, 0, 1]}     # 7
