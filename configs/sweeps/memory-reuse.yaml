# Reuse across rays: bytes per ray and rays per second against the object-stationary ray batch
# R, for DDR4 and GDDR6, in owned geometry (each record carries its 12 face planes), at kpr 64
# with pipelined lanes and no group serialisation, so that memory can bind (docs/memory.md).
# R = 1 is the ray-stationary traffic.
config: ../paper.yaml
scene: ../../scenes/memory/reuse.yaml
set: {memory.kind: dram, memory.latency: 100, memory.max_outstanding: 64, memory.buffer: 16384,
      memory.geometry: owned, kpr: 64, dataflow.kind: object_stationary, cr.timing: pipelined,
      mtr2.pipelined: true, to.pipelined: true, cross.groups_in_flight: 0,
      cross.comparator: tree, cross.distribution_width: 64}
grid:
  memory.preset: [ddr4_3200, gddr6]
  dataflow.ray_batch: [1, 2, 4, 8, 16, 32, 64, 128, 256]
