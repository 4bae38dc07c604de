# Two objects with exactly the same t: the lowest index wins (an exact object tie).
objects:
  - {prototype: faces6, position: [0, 0, 5]}
  - {prototype: faces6, position: [0, 0, 5]}
  - {prototype: faces6, position: [0.5, 0, 5]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [0.7, 0, 0], direction: [0, 0, 1]}
