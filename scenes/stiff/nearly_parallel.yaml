# Rays nearly parallel to faces: |div| from 1e-10 down to 1e-30 on the x faces, so their t
# are huge and must not win over the z faces.
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [0, 0, 0], direction: [1e-10, 0, 1]}
  - {origin: [0, 0, 0], direction: [1e-20, 0, 1]}
  - {origin: [0, 0, 0], direction: [1e-30, 0, 1]}
  - {origin: [0.999999, 0, 0], direction: [1e-7, 0, 1]}  # leaves the x slab at z ~ 10, past the cube
