# Rays that touch an edge from outside: t_in = t_out, a miss by the strict rule.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [-2, 0, 5], direction: [1, 1, 0]}    # touches the edge x = -1, y = 1
  - {origin: [0, 0, 3], direction: [1, 0, 1]}     # touches the edge x = 1, z = 4
  - {origin: [0, 0, 3], direction: [0, 1, 1]}     # touches the edge y = 1, z = 4
