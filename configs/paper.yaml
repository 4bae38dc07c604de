# raycross architecture: the design of the 2017 paper (Malcheva, Zavadskaya, Kudoyar).
#
# The CR block tests the faces one after another, each taking the full P0BL + A1 + divider +
# compare latency; the distributor hands one object per cycle to the lanes; a sequential
# comparator takes the group's results one by one against the minimum of the earlier groups;
# the CROSS automaton handles one group at a time (the next group is distributed once the
# comparator has resolved the current one); sin/cos come from a finite ROM table.
# Keys as documented in configs/default.yaml; all times in cycles.

kpr: 8
clock_period_ns: 1.0

sim:
  engine: auto

arith:
  format: fp64

latency:
  mul: 3
  add: 1
  div: 16               # the exact divider in 16 cycles: 4 of fp64's 55 quotient bits a cycle
  cmp: 1

rom:
  values: table
  entries: 4096         # step 360/4096 = 0.088 degrees; angles read their nearest node
  word_frac_bits: 16    # 16 fractional bits per word
  latency: 1
  ports: 0              # every lane reads its own ROM copy

mtr2:
  pipelined: false
to:
  pipelined: false

cr:
  timing: sequential

cross:
  d1_latency: 16
  distribution_width: 1
  group_overhead: 0
  groups_in_flight: 1   # one group at a time
  comparator: sequential

fifo:
  depth: 1

trace:
  enabled: false
  file: trace.vcd
  lanes: 8
  start_cycle: 0
  end_cycle: 0

elaboration:
  prune: true           # the paper's scenes use every block; see configs/default.yaml

capacity:               # sized for the paper's databases: 5 million objects of up to 36 faces
  objects: 5000000
  faces: 36
  prototypes: 16
# cost: the built-in table of configs/default.yaml
