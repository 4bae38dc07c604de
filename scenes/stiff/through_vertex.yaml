# Rays entering through a vertex or an edge: two or three entering faces give the same t; the
# first face in order stays (an exact entry tie).
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [-2, -2, 3], direction: [1, 1, 1]}   # vertex: faces 1, 3, 5 at t = 1
  - {origin: [-2, 0, 3], direction: [1, 0, 1]}    # edge: faces 1 and 3 at t = 1
  - {origin: [2, 2, 7], direction: [-1, -1, -1]}  # the opposite vertex
