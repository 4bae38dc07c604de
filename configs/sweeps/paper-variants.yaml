# What changes the picture: the paper's design with its three serial mechanisms changed in
# every combination (pipelined CR, a comparator tree, a distributor handing 16 objects per
# cycle), 36-face objects (1 million: enough for the curves' shape), kpr = 1 .. 4096.
config: ../paper.yaml
scene: ../../scenes/paper/fig7.yaml
scene_set: {objects.generate.count: 1000000}
grid:
  cr.timing: [sequential, pipelined]
  cross.comparator: [sequential, tree]
  cross.distribution_width: [1, 16]
  kpr: [1, 4, 16, 64, 256, 512, 1024, 2048, 4096]
