# A far object seen obliquely: O - P ~ 1e7 in two coordinates.
objects:
  - {prototype: faces6, position: [0, 0, 10000000]}
rays:
  - {origin: [-5000000, 0, 0], direction: [0.5, 0, 1]}
  - {origin: [-5000000, 3000000, 0], direction: [0.5, -0.3, 1]}
