# The most rays per second in at most 20 mm^2 with no more than 0.1% hit flips against the exact
# reference (docs/explore.md): kpr, the datapath's format, the divider, the sin/cos table's size
# and the blocks' pipelining, on the 50-object scene seen by a 32 x 24 camera (768 rays, every
# one compared with the exact reference: 0.1% of 768 is less than one ray, so no ray may flip).
# Private ROMs (rom.ports: 0), so that every trial runs on the fast engine.
config: ../default.yaml
scene: ../../scenes/mixed50.yaml
scene_set: {camera.width: 32, camera.height: 24}
set: {rom.ports: 0, rom.values: table, rom.word_frac_bits: 16, error.rays: all}
space:
  kpr: {int: [1, 64]}
  arith.format: {choice: [fp64, fp32, fp16, bf16, fixed]}
  divider.kind: {choice: [exact, newton_raphson, digit_recurrence]}
  rom.entries: {choice: [256, 1024, 4096, 16384]}
  cr.timing: {choice: [sequential, pipelined]}
  mtr2.pipelined: {choice: [false, true]}
  to.pipelined: {choice: [false, true]}
objectives:
  rays_per_second: max
  resources.built.area_um2: min
constraints:
  resources.built.area_um2: {max: 20.0e6}
  hit_disagree_rate: {max: 0.001}
search:
  sampler: nsga2        # NSGA-II: a population of 10, 4 generations after the first
  population: 10
  trials: 50
  batch: 2              # two trials at a time: the machine's two cores
  seed: 1
spot_check: 3           # the best in each objective and the front again on the SystemC threads
