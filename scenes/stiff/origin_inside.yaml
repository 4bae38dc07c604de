# Origins inside the object: t_in < 0 < t_out, counted as inside, not a hit.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [0, 0, 5], direction: [0, 0, 1]}
  - {origin: [0.9, -0.9, 4.1], direction: [1, 2, 3]}
