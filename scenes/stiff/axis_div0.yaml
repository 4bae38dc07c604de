# Axis-aligned rays against an axis-aligned cube: every face parallel to the ray has div = 0
# exactly, so only the sign of dev decides (docs/format.md §1).
objects:
  - {prototype: faces6, position: [0, 0, 5]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}     # hit -z face at t = 4
  - {origin: [-5, 0, 5], direction: [1, 0, 0]}    # hit -x face at t = 4
  - {origin: [0, -5, 5], direction: [0, 1, 0]}    # hit -y face at t = 4
  - {origin: [0.5, 0.5, 0], direction: [0, 0, 2]} # t in units of V: 2
  - {origin: [3, 0, 0], direction: [0, 0, 1]}     # outside the x slab: miss
