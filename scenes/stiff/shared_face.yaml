# Two cubes sharing the face x = 0: no ray passes between them, including rays in that plane
# and rays 1e-12 to either side of it (which side wins is below the resolution of formats
# narrower than fp64 at |O - P| ~ 1, but a hit it always is: tb/cli/test_stability.cpp).
objects:
  - {prototype: faces6, position: [-1, 0, 5]}
  - {prototype: faces6, position: [1, 0, 5]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [1e-12, 0.3, 0], direction: [0, 0, 1]}
  - {origin: [-1e-12, 0.3, 0], direction: [0, 0, 1]}
  - {origin: [-0.5, 0, 0], direction: [0.1, 0, 1]}   # crosses x = 0 inside the cubes
