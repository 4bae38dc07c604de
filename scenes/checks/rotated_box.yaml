# Hand-checked scene: a 2 x 1 x 3 box with its corner at its own origin (x in [0, 2],
# y in [0, 1], z in [0, 3]), faces in a non-cube order and two of them in the explicit-normal
# form. Object 0 is unrotated at the origin; objects 1 and 2 are turned about z only
# (psi = 90 and 45 degrees): with theta = gamma = 0 the z row of D is exactly (0, 0, 1), so
# rays along z get exact t whatever the precision of sin/cos, and only their hit/miss depends
# on the turn (each is far from an edge). Expected results: rotated_box.expected.csv.
#   ray 0: along +x from x = -5: enters the -x face (face 0) at x = 0: t = 5.
#   ray 1: along -y from y = 5: enters the +y face (face 1) at y = 1: t = 4.
#   ray 2: along +z from z = -2: enters the -z face (face 2) at z = 0: t = 2.
#   ray 3: along -z from z = 10: enters the +z face (face 5) at z = 3: t = 7.
#   ray 4: along -x from x = 7: enters the +x face (face 3) at x = 2: t = 5.
#   ray 5: along +y from y = -3: enters the -y face (face 4) at y = 0: t = 3.
#   ray 6: object 1 (psi = 90) covers x in [19, 20], y in [20, 22]: (19.5, 21.5) is inside:
#          face 2 at t = 4 (unturned it would be a miss).
#   ray 7: (21, 20.5) is inside the unturned footprint but outside the turned one: miss.
#   ray 8: object 2 (psi = 45): offset (0.5, 1.2) is (1.20, 0.49) in object coordinates,
#          inside: from z = 5 with direction (0, 0, -2), face 5 at t = 1.
#   ray 9: offset (1.5, 0.2) is (1.20, -0.92) in object coordinates, outside: miss.
prototypes:
  box:
    vertices: [[0, 0, 0], [2, 0, 0], [2, 1, 0], [0, 1, 0],
               [0, 0, 3], [2, 0, 3], [2, 1, 3], [0, 1, 3]]
    faces:
      - {loop: [0, 4, 7, 3], normal: [-2, 0, 0]}   # face 0 (-x)
      - [2, 3, 7, 6]                               # face 1 (+y)
      - [0, 3, 2, 1]                               # face 2 (-z)
      - [1, 2, 6, 5]                               # face 3 (+x)
      - [0, 1, 5, 4]                               # face 4 (-y)
      - {loop: [4, 5, 6, 7], normal: [0, 0, 1]}    # face 5 (+z)
objects:
  - {prototype: box, position: [0, 0, 0]}                       # 0
  - {prototype: box, position: [20, 20, 0], angles: [90, 0, 0]} # 1
  - {prototype: box, position: [40, 20, 0], angles: [45, 0, 0]} # 2
rays:
  - {origin: [-5, 0.5, 1], direction: [1, 0, 0]}        # 0
  - {origin: [1, 5, 1], direction: [0, -1, 0]}          # 1
  - {origin: [1, 0.5, -2], direction: [0, 0, 1]}        # 2
  - {origin: [1, 0.5, 10], direction: [0, 0, -1]}       # 3
  - {origin: [7, 0.5, 1], direction: [-1, 0, 0]}        # 4
  - {origin: [1, -3, 1], direction: [0, 1, 0]}          # 5
  - {origin: [19.5, 21.5, -4], direction: [0, 0, 1]}    # 6
  - {origin: [21, 20.5, -4], direction: [0, 0, 1]}      # 7
  - {origin: [40.5, 21.2, 5], direction: [0, 0, -2]}    # 8
  - {origin: [41.5, 20.2, 5], direction: [0, 0, -1]}    # 9
