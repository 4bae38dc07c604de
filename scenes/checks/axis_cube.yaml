# Hand-checked scene: one axis-aligned cube of side 2 centred at (0, 0, 5), so it spans
# x, y in [-1, 1] and z in [4, 6]. Face order as in docs/format.md §2: 0 +z, 1 -z, 2 +x, 3 -x,
# 4 +y, 5 -y. Expected results (docs/format.md §3 format): axis_cube.expected.csv.
#   ray 0: from the origin along +z: enters the -z face (face 1) at z = 4: hit, t = 4.
#   ray 1: the same with direction (0, 0, 2): t is in units of the direction: t = 2.
#   ray 2: x = 3 is outside the x slab (the +x face has div = 0 and dev > 0): miss.
#   ray 3: origin at the cube's centre: t_in = -1 < 0 < t_out, inside, not a hit.
#   ray 4: origin above the cube going away (+z): the cube is behind the origin: miss.
#   ray 5: from z = 10 along -z: enters the +z face (face 0) at z = 6: hit, t = 4.
#   ray 6: runs inside the plane x = 1 of face 2 (div = 0, dev = 0): a ray lying in a face
#          plane counts as inside it: hit through face 1 at t = 4.
#   ray 7: from (-2, 0, 5) along (1, 1, 0): touches the edge x = -1, y = 1 at t = 1 where
#          t_in = t_out = 1: touching is a miss.
#   ray 8: from (-2, 0, 3) along (1, 0, 1): enters through the edge x = -1, z = 4, where faces
#          1 and 3 both give t = 1; the first face in order stays: face 1, t = 1.
#   ray 9: from (-2, -2, 3) along (1, 1, 1): enters through vertex 0 where faces 1, 3 and 5 all
#          give t = 1: face 1, t = 1 (it leaves through vertex 6 at t = 3).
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
  - {prototype: cube, position: [0, 0, 5]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}     # 0
  - {origin: [0, 0, 0], direction: [0, 0, 2]}     # 1
  - {origin: [3, 0, 0], direction: [0, 0, 1]}     # 2
  - {origin: [0, 0, 5], direction: [0, 0, 1]}     # 3
  - {origin: [0, 0, 10], direction: [0, 0, 1]}    # 4
  - {origin: [0, 0, 10], direction: [0, 0, -1]}   # 5
  - {origin: [1, 0, 0], direction: [0, 0, 1]}     # 6
  - {origin: [-2, 0, 5], direction: [1, 1, 0]}    # 7
  - {origin: [-2, 0, 3], direction: [1, 0, 1]}    # 8
  - {origin: [-2, -2, 3], direction: [1, 1, 1]}   # 9
