# The example scene of docs/format.md §2: a cube of side 2 at (0, 0, 10) turned by angles
# [30, 0, 45], with a few more rays. Expected (double-precision reference):
#   ray 0: from the origin along +z: hit, object 0, face 1, t = 8.5857864376269042 (10 - sqrt 2).
#   ray 1: from (5, 5, 0) along +z: miss.
#   ray 2: from the cube's centre along +x: the origin is inside: not a hit.
#   ray 3: from z = 20 along +z: the cube is behind the origin: miss.
#   ray 4: from z = 20 along -z: hit, object 0, face 0, t = 8.5857864376269042.
#   ray 5: from (-10, 0.5, 10) along +x: hit, object 0, face 3, t = 8.5566243270259363.
prototypes:                      # convex polyhedra in their own coordinates, by name
  cube:
    vertices: [[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1],
               [-1,-1, 1], [1,-1, 1], [1,1, 1], [-1,1, 1]]
    faces:                       # vertex indices, counter-clockwise seen from outside
      - [4, 5, 6, 7]             # face 0 (+z)
      - [0, 3, 2, 1]             # face 1 (-z)
      - [1, 2, 6, 5]             # face 2 (+x)
      - [0, 4, 7, 3]             # face 3 (-x)
      - [2, 3, 7, 6]             # face 4 (+y)
      - [0, 1, 5, 4]             # face 5 (-y)
objects:
  - {prototype: cube, position: [0, 0, 10], angles: [30, 0, 45]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}        # 0: hit
  - {origin: [5, 5, 0], direction: [0, 0, 1]}        # 1: miss
  - {origin: [0, 0, 10], direction: [1, 0, 0]}       # 2: inside, not a hit
  - {origin: [0, 0, 20], direction: [0, 0, 1]}       # 3: behind, miss
  - {origin: [0, 0, 20], direction: [0, 0, -1]}      # 4: hit from the other side
  - {origin: [-10, 0.5, 10], direction: [1, 0, 0]}   # 5: hit from the side
