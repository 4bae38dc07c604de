# raycross architecture: the default that `raycross run` uses in the README.
#
# An ideal datapath (double precision, sin/cos exact to double precision), so results are the
# ideal intersections to double precision, on the paper's block structure (sequential CR, one
# object dispatched per cycle, sequential comparator) with groups free to overlap as far as the
# FIFOs allow. Every key is listed with its meaning; all times are cycles of one clock.
# Any key can be overridden on the command line: --set kpr=64, --set cr.timing=pipelined.

kpr: 8                  # parallel lanes (MTR2 + TO + CR each), 1..4096; any count, not only 2^n
clock_period_ns: 1.0    # length of one cycle: the VCD's time axis, and stats.json's
                        # time_per_ray_ns, rays_per_second and power_w; no cycle count
                        # depends on it

sim:
  engine: auto          # threads: a SystemC process per block; fast: the same model as exact
                        # recurrences (no VCD, same cycles); auto: fast unless tracing

arith:                  # the datapath's number format, rounded after every operation
  format: fp64          # fp64, fp32, fp16, bf16 (IEEE, round to nearest even, the format's
                        # range and subnormals) or fixed (two's complement, sc_fix)
  int_bits: 20          # fixed: integer bits including the sign (int_bits + frac_bits <= 53);
                        # auto: as many as the scene's values need (docs/elaboration.md)
  frac_bits: 24         # fixed: fractional bits
  rounding: nearest_even  # fixed: nearest_even, nearest, truncate (towards -inf), truncate_zero
  overflow: saturate    # fixed: saturate or wrap
  stages:               # a stage's own format: any of the keys above, the rest are arith's
                        # (e.g. --set arith.stages.plane.format=fp16); a value entering a
                        # stage is rounded into its format (docs/numerics.md)
    matrix: {}          # MTR2: D from the ROM's words
    transform: {}       # TO: D (O - P) and D V
    plane: {}           # CR: dev = n.o + d and div = n.v per face
    divider: {}         # CR: t = -dev/div and its compares, and the comparator's

latency:                # unit latencies the block latencies are built from (see docs/timing.md)
  mul: 3                # M1, one multiplier
  add: 1                # A1, one adder
  div: 12               # the divider of t = -dev/div
  cmp: 1                # one comparator
  by_format:            # per format, the row of the active arith.format replaces these
    fp64: {mul: 3, add: 1, div: 12, cmp: 1}
    fp32: {mul: 2, add: 1, div: 8, cmp: 1}
    fp16: {mul: 1, add: 1, div: 5, cmp: 1}
    bf16: {mul: 1, add: 1, div: 4, cmp: 1}
    fixed: {mul: 1, add: 1, div: 6, cmp: 1}

divider:                # the divider of t = -dev/div (docs/numerics.md)
  kind: exact           # exact: correctly rounded, latency.div cycles;
                        # newton_raphson: 1 + iterations (2 mul + add) + mul cycles;
                        # digit_recurrence: ceil(quotient_bits / bits_per_cycle) + 1 cycles
  seed_bits: 8          # newton_raphson: seed table of 2^seed_bits entries
  iterations: 2         # newton_raphson: refinement steps
  quotient_bits: 24     # digit_recurrence: quotient bits (truncated)
  bits_per_cycle: 1     # digit_recurrence: radix-2 stages per cycle
  cross_multiply: false # true: CR compares candidates by cross-multiplication (M1 instead of
                        # the divider per face) and divides once per object for t0

error:                  # stats.json `error`: the model against an exact rational reference
  rays: 256             # rays compared, evenly spaced over the scene's, when the scene has more
                        # than max_pairs ray-object pairs; within max_pairs every ray is (a
                        # sample could only miss flips there); all: every ray, whatever
                        # max_pairs says; 0: no report
  max_pairs: 20000      # the pair budget: fewer rays when rays x objects would exceed this
                        # (none when one ray's objects exceed it: skipped)

rom:                    # sin/cos for MTR2, shared by all lanes
  values: ideal         # ideal: exact to double precision; table: `entries` quantised words
  entries: 4096         # table entries over the full circle (step 360/entries degrees)
  word_frac_bits: 0     # fractional bits of a table word (0: full double)
  latency: 1            # cycles from a read's grant to its data
  ports: 3              # reads granted per cycle, shared by all lanes (an object needs 3);
                        # 0: every lane has a private ROM (no contention)
  interpolation: nearest  # table: nearest node, or linear between the two nearest (two reads
                        # per angle, then M1 + A1; errors (2 pi/N)^2/8 against pi/N)

mtr2:
  pipelined: false      # false: one object at a time; true: accepts one object per cycle
to:
  pipelined: false      # same for TO (CC + CCV1)

cr:
  timing: sequential    # sequential: each face takes the full P0BL+A1+DIV+CMP latency in turn
                        # pipelined: one face per cycle after that fill latency

cross:
  d1_latency: 16        # division automaton D1 (K_gr = ceil(K_ob/kpr)), once per run
  distribution_width: 1 # objects the distributor hands to lanes per cycle
  group_overhead: 0     # cycles the distributor spends starting each group
  groups_in_flight: 0   # groups dispatched but unresolved at once; 0: only the FIFOs limit
  comparator: sequential  # sequential: one result per `cmp` cycles; tree: pipelined tree

fifo:
  depth: 2              # depth of every FIFO between blocks (transactions)

trace:                  # VCD output (also enabled by --vcd FILE)
  enabled: false
  file: trace.vcd       # relative to --out
  lanes: 8              # trace lanes 0..7; or a list of lane indices, e.g. [0, 255, 511]
  start_cycle: 0        # first cycle recorded
  end_cycle: 0          # last cycle recorded; 0: to the end of the run

elaboration:
  prune: true           # build only the hardware the scene uses (docs/elaboration.md);
                        # false (or --no-prune): the full architecture, for comparison

memory:                 # where the objects' records come from (docs/memory.md)
  kind: ideal           # ideal: at the distributor when wanted (no fetch unit); dram: fetched
                        # through a TLM-2.0 socket from a memory with the figures below
  preset: none          # ddr4_3200 (25.6 GB/s, 1 channel), gddr6 (448 GB/s, 8), hbm2e (460.8
                        # GB/s, 8): replaces bandwidth and channels at clock_period_ns;
                        # none: the two below
  bandwidth: 32.0       # bytes per cycle over all channels
  latency: 100          # cycles from a request to its data on an idle channel
  burst: 64             # bytes one request reads
  channels: 1           # bursts interleaved over channels by address
  max_outstanding: 16   # requests in flight
  buffer: 4096          # bytes of on-chip record buffer in front of the distributor
  geometry: instanced   # instanced: face planes on chip per prototype; owned: each object's
                        # record carries its own face planes (the paper's database)
  record_format: fp64   # fp64, fp32, fp16, bf16: how positions, angles and owned planes are
                        # stored (angles as ROM indices with a nearest-node table ROM)

dataflow:
  kind: ray_stationary  # ray_stationary: each ray streams every object (the paper);
                        # object_stationary: each group is fetched once for ray_batch rays
  ray_batch: 1          # object_stationary: rays per batch (their best hits in a ray buffer)

capacity:               # what the full architecture is sized for (counters, face storage);
                        # a scene beyond it is an error
  objects: 4294967296   # objects per scene
  faces: 4096           # faces of the largest prototype
  prototypes: 65536     # distinct prototypes

# Area (um^2 per instance) and energy (pJ per operation, or per bit accessed) that turn the
# resource and action counts into stats.json's `resources` (docs/elaboration.md). 45 nm, 0.9 V.
# fp16 and fp32 adders and multipliers, and memory access energy: M. Horowitz, "Computing's
# energy problem (and what we can do about it)", ISSCC 2014, pp. 10-14. fp64 scaled from fp32
# (multiplier by the significand width squared, (53/24)^2; adder by the width, 2x); bf16 from
# fp16 (8- against 11-bit significand). Comparator: an integer subtraction of the word width
# (Horowitz: 32-bit add, 137 um^2, 0.1 pJ).
# Divider (div): area of one radix-2 digit-recurrence stage, a (p+2)-bit subtractor with its
# quotient-digit select (137 um^2 x (p+2)/32), and energy of one division, p+2 subtractions.
# How many stages a divider has follows the latency it is given (M. D. Ercegovac, T. Lang,
# "Division and Square Root: Digit-Recurrence Algorithms and Implementations", Kluwer 1994;
# S. F. Oberman, M. J. Flynn, "Division algorithms and implementations", IEEE Trans. Computers
# 46(8), 1997): an iterative divider of latency L retires ceil((p+2)/(L-1)) quotient bits a
# cycle (the last cycle normalises), so it has that many stages and one register set (partial
# remainder, divisor, quotient: 3 (p+2) bits); a digit recurrence has bits_per_cycle stages
# (its quotient register quotient_bits wide).
# Under cr.timing: pipelined CR starts a division every cycle, so its divider is fully
# pipelined: all p+2 (or quotient_bits) stages and one register set per cycle of its latency.
# Newton-Raphson: two multipliers and an adder (2 iterations + 1 and iterations unrolled when
# pipelined), its seed table in memory bits, register sets of three words.
# Pipeline registers: a pipelined MTR2, TO or CR holds one stage register set per cycle of its
# latency (MTR2: D's 9 words; TO: its 6 output words; CR: dev, div and the face index per face
# cycle outside the divider), costed as register_bit each.
# register_bit: Nangate 45 nm Open Cell Library DFF_X1. memory_bit: 45 nm 6T SRAM cell
# (0.346 um^2, Mistry et al., IEDM 2007), 10 pJ per 64-bit read of an 8 KB SRAM (Horowitz).
cost:
  formats:
    fp64:
      mul: {area_um2: 37552, energy_pj: 18.04}
      add: {area_um2: 8368, energy_pj: 1.8}
      div: {area_um2: 235.46875, energy_pj: 9.45}
      cmp: {area_um2: 274, energy_pj: 0.2}
    fp32:
      mul: {area_um2: 7700, energy_pj: 3.7}
      add: {area_um2: 4184, energy_pj: 0.9}
      div: {area_um2: 111.3125, energy_pj: 2.11}
      cmp: {area_um2: 137, energy_pj: 0.1}
    fp16:
      mul: {area_um2: 1640, energy_pj: 1.1}
      add: {area_um2: 1360, energy_pj: 0.4}
      div: {area_um2: 55.65625, energy_pj: 0.53}
      cmp: {area_um2: 67, energy_pj: 0.05}
    bf16:
      mul: {area_um2: 867, energy_pj: 0.58}
      add: {area_um2: 1360, energy_pj: 0.4}
      div: {area_um2: 42.8125, energy_pj: 0.31}
      cmp: {area_um2: 67, energy_pj: 0.05}
    fixed:              # 32-bit integer units, scaled to int_bits + frac_bits: multiplier by
                        # (bits/32)^2, adder, comparator and divider stage by bits/32 (a
                        # division's energy by (bits/32)^2)
      mul: {area_um2: 3495, energy_pj: 3.1}
      add: {area_um2: 137, energy_pj: 0.1}
      div: {area_um2: 145.5625, energy_pj: 3.61}
      cmp: {area_um2: 137, energy_pj: 0.1}
  register_bit: {area_um2: 4.522, energy_pj: 0}     # FIFO, register and pipeline stage bits
  memory_bit: {area_um2: 0.346, energy_pj: 0.15625} # ROM and face-storage bits; energy per
                                                    # bit read, and per FIFO bit moved
  dram_bit: {energy_pj: 20.0}  # per bit the fetch unit reads from memory: DDR's, M. Horowitz,
                               # ISSCC 2014 (about 4 for HBM2: M. O'Connor et al., MICRO 2017)
