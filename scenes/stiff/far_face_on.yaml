# A far object seen face-on: the origin 1e7 away (t ~ 1e7).
objects:
  - {prototype: faces6, position: [0, 0, 10000000]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [0.5, -0.5, 0], direction: [0, 0, 1]}
