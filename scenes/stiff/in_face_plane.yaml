# Rays lying in a face's plane (div = 0 and dev = 0): they count as inside that face.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [1, 0, 0], direction: [0, 0, 1]}     # in the plane x = 1: hit at t = 4
  - {origin: [0, -1, 0], direction: [0, 0, 1]}    # in the plane y = -1
  - {origin: [-3, 0, 6], direction: [1, 0, 0]}    # in the plane z = 6
