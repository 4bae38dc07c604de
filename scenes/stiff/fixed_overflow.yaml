# Coordinates beyond a Q20.24 word (|x| < 2^19 = 524288): the fixed-point datapath saturates.
objects:
  - {prototype: faces6, position: [0, 0, 1000000]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
