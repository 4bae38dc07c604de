# Rays along an edge: in two face planes at once.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [1, 1, 0], direction: [0, 0, 1]}
  - {origin: [-1, 1, 0], direction: [0, 0, 1]}
  - {origin: [-3, -1, 4], direction: [1, 0, 0]}
