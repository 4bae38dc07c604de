# -0.0 components: div = -0.0 must act as 0, and -0.0 origins as 0.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [0, 0, 0], direction: [-0.0, -0.0, 1]}
  - {origin: [-0.0, -0.0, -0.0], direction: [0, 0, 1]}
  - {origin: [1, -0.0, 0], direction: [-0.0, 0, 1]}   # in the plane x = 1 as well
