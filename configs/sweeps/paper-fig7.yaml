# The paper's grid (Fig. 6 and 7): 5 million objects, kpr = 1, 2, 4, ..., 1024, objects of 4, 8,
# 12, 24 and 36 faces, under the paper's design. `tools/plot_paper.py` turns the sweep.csv into
# the figures of docs/paper-reproduction.md.
config: ../paper.yaml
scene: ../../scenes/paper/fig7.yaml
grid:
  scene.objects.generate.faces: [4, 8, 12, 24, 36]
  kpr: [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024]
