# The object behind the ray: both t negative, a miss.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [0, 0, 10], direction: [0, 0, 1]}
  - {origin: [0, 0, 10], direction: [0.01, 0.01, 1]}
