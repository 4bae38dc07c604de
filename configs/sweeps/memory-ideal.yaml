# The same grid as memory-kpr.yaml with ideal memory: the compute-bound rate it is measured
# against (docs/memory.md).
config: ../paper.yaml
scene: ../../scenes/paper/fig7.yaml
grid:
  scene.objects.generate.faces: [4, 8, 12, 24, 36]
  kpr: [1, 4, 16, 64, 256, 1024]
