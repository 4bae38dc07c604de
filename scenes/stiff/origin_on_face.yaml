# The origin on the entry face: t_in = 0, a hit at t = 0.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [0, 0, 4], direction: [0, 0, 1]}
  - {origin: [0.25, 0.5, 4], direction: [0.5, 0, 1]}
  - {origin: [-1, 0.5, 5], direction: [1, 0, 0]}
