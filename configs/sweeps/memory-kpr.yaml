# Where memory binds: rays per second against kpr for each bandwidth preset, in both geometries,
# for the paper's face counts, one ray against its 5 million objects (scenes/paper/fig7.yaml),
# under the paper's design with records in memory. docs/memory.md shows the figures and the
# commands.
config: ../paper.yaml
scene: ../../scenes/paper/fig7.yaml
set: {memory.kind: dram, memory.latency: 100, memory.max_outstanding: 64, memory.buffer: 16384}
grid:
  memory.preset: [ddr4_3200, gddr6, hbm2e]
  memory.geometry: [instanced, owned]
  scene.objects.generate.faces: [4, 8, 12, 24, 36]
  kpr: [1, 4, 16, 64, 256, 1024]
