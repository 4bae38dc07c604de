# A small sweep (8 points, a few seconds): lanes and CR timing on the shipped 50-object scene,
# then two explicit points. Run it with
#   build/raycross sweep configs/sweeps/smoke.yaml --out out/smoke
# and read out/smoke/sweep.csv. Format and outputs: docs/sweeps.md.
config: ../default.yaml          # paths are relative to this file
scene: ../../scenes/mixed50.yaml
set: {cross.comparator: tree}    # fixed for every point
grid:                            # 3 x 2 points, the last key varying fastest
  kpr: [1, 8, 64]
  cr.timing: [sequential, pipelined]
points:                          # appended after the grid
  - {kpr: 16, fifo.depth: 4}
  - {kpr: 8, rom.ports: 0}
