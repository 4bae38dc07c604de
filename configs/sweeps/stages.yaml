# Which stage needs the precision (docs/numerics.md): a datapath in one format throughout, and
# the same with one stage (MTR2's matrix, TO's transform, CR's plane sums, CR's divider) in
# another, on the 50-object scene seen by a 32 x 24 camera with exact sin/cos (768 rays, 256
# compared with the exact reference). `tools/plot_stages.py` draws error against cycles and
# against area from its sweep.csv.
config: ../default.yaml
scene: ../../scenes/mixed50.yaml
scene_set: {camera.width: 32, camera.height: 24}
set: {rom.ports: 0}
points:
  - {arith.format: fp32}
  - {arith.format: fp16}
  - {arith.format: bf16}
  - {arith.format: fp32, arith.stages.matrix.format: fp16}
  - {arith.format: fp32, arith.stages.transform.format: fp16}
  - {arith.format: fp32, arith.stages.plane.format: fp16}
  - {arith.format: fp32, arith.stages.divider.format: fp16}
  - {arith.format: fp32, arith.stages.matrix.format: bf16}
  - {arith.format: fp32, arith.stages.transform.format: bf16}
  - {arith.format: fp32, arith.stages.plane.format: bf16}
  - {arith.format: fp32, arith.stages.divider.format: bf16}
  - {arith.format: fp16, arith.stages.matrix.format: fp32}
  - {arith.format: fp16, arith.stages.transform.format: fp32}
  - {arith.format: fp16, arith.stages.plane.format: fp32}
  - {arith.format: fp16, arith.stages.divider.format: fp32}
  - {arith.format: fp16, arith.stages.matrix.format: fp32, arith.stages.transform.format: fp32}
  - {arith.format: fp32, arith.stages.plane.format: fp16, arith.stages.divider.format: fp16}
