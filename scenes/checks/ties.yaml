# Hand-checked scene: equal t. Axis-aligned cubes of side 2: object 0 and object 4 both at
# (10, 10, 5); objects 1, 2 and 3 overlap, centred at x = 0.5, -0.5 and 0, all spanning
# y in [-1, 1] and z in [4, 6]. On equal t the lowest object index wins; within one object
# the first face in order wins. Expected results: ties.expected.csv.
#   ray 0: origin along +z: objects 1, 2, 3 all enter at t = 4: object 1, face 1, hits 3.
#   ray 1: from z = 10 along -z: the same three at t = 4 through face 0: object 1, hits 3.
#   ray 2: from (8, 10, 3) along (1, 0, 1): enters objects 0 and 4 through the edge of faces
#          1 and 3 at t = 1: object 0, face 1, hits 2.
#   ray 3: x = 1.25 is only inside object 1 (x in [-0.5, 1.5]): object 1, t = 4, hits 1.
#   ray 4: x = -1.25 is only inside object 2 (x in [-1.5, 0.5]): object 2, t = 4, hits 1.
#   ray 5: as ray 4 from z = 10 with direction (0, 0, -2): object 2, face 0, t = 2, hits 1.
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
  - {prototype: cube, position: [10, 10, 5]}    # 0
  - {prototype: cube, position: [0.5, 0, 5]}    # 1
  - {prototype: cube, position: [-0.5, 0, 5]}   # 2
  - {prototype: cube, position: [0, 0, 5]}      # 3
  - {prototype: cube, position: [10, 10, 5]}    # 4
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}        # 0
  - {origin: [0, 0, 10], direction: [0, 0, -1]}      # 1
  - {origin: [8, 10, 3], direction: [1, 0, 1]}       # 2
  - {origin: [1.25, 0, 0], direction: [0, 0, 1]}     # 3
  - {origin: [-1.25, 0, 0], direction: [0, 0, 1]}    # 4
  - {origin: [-1.25, 0, 10], direction: [0, 0, -2]}  # 5
