# Error against run time (docs/numerics.md): every datapath format with each divider model and
# two sin/cos sources (exact, and a 1024-entry table of 14-bit words), on the 50-object scene
# seen by a 32 x 24 camera (768 rays, 256 of them compared with the exact reference). The
# explicit points store the records (positions, angles and, in owned geometry, face planes) in
# a reduced memory.record_format under the fp64 datapath with the exact divider, and fp16
# records under an fp32 datapath: the storage format's share of the error.
# `tools/plot_numerics.py` draws error against cycles (with the Pareto front) and against
# simulator wall time from its sweep.csv.
config: ../default.yaml
scene: ../../scenes/mixed50.yaml
scene_set: {camera.width: 32, camera.height: 24}
set: {rom.ports: 0, rom.entries: 1024, rom.word_frac_bits: 14, divider.quotient_bits: 24,
      divider.iterations: 2}
grid:
  arith.format: [fp64, fp32, fp16, bf16, fixed]
  divider.kind: [exact, newton_raphson, digit_recurrence]
  rom.values: [ideal, table]
points:
  - {arith.format: fp64, divider.kind: exact, rom.values: ideal, memory.geometry: owned, memory.record_format: fp32}
  - {arith.format: fp64, divider.kind: exact, rom.values: table, memory.geometry: owned, memory.record_format: fp32}
  - {arith.format: fp64, divider.kind: exact, rom.values: ideal, memory.geometry: owned, memory.record_format: fp16}
  - {arith.format: fp64, divider.kind: exact, rom.values: table, memory.geometry: owned, memory.record_format: fp16}
  - {arith.format: fp64, divider.kind: exact, rom.values: ideal, memory.geometry: owned, memory.record_format: bf16}
  - {arith.format: fp64, divider.kind: exact, rom.values: table, memory.geometry: owned, memory.record_format: bf16}
  - {arith.format: fp32, divider.kind: exact, rom.values: ideal, memory.geometry: owned, memory.record_format: fp16}
  - {arith.format: fp32, divider.kind: exact, rom.values: table, memory.geometry: owned, memory.record_format: fp16}
