# Sizing the sin/cos ROM (docs/numerics.md): table entries, word width and nearest or linear
# reads, on the paper's fp64 design (one group at a time, so the ROM's read is on the critical
# path once per group) and the 50-object scene seen by a 32 x 24 camera (768 rays, 256 compared
# with the exact reference). The fp64 datapath leaves the ROM's pose error alone in t_rel_max.
# `tools/plot_rom.py` draws error against the ROM's bits and against cycles.
config: ../paper.yaml
scene: ../../scenes/mixed50.yaml
scene_set: {camera.width: 32, camera.height: 24}
grid:
  rom.interpolation: [nearest, linear]
  rom.word_frac_bits: [12, 16, 24]
  rom.entries: [64, 256, 1024, 4096, 16384]
