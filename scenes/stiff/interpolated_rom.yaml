# Non-orthogonal matrices from an interpolated ROM (the catalogue runs this case with a
# 64-entry table of 12-bit words, linear interpolation): every angle lies between two nodes,
# where a + f (b - a) gives sin^2 + cos^2 < 1, so D = MTR2(sin, cos) is not a rotation
# (D D^T - I up to about 1e-3) and TO scales and shears the ray a little. The datapath must
# still compute what that D implies: the expected results are the exact reference on the
# ROM's own sin/cos. A 1 x 2 x 3 box at three places and distances, rays along the axes and
# oblique, well inside the faces.
prototypes:
  box:
    vertices: [[-0.5, -1, -1.5], [0.5, -1, -1.5], [0.5, 1, -1.5], [-0.5, 1, -1.5],
               [-0.5, -1, 1.5], [0.5, -1, 1.5], [0.5, 1, 1.5], [-0.5, 1, 1.5]]
    faces: [[4, 5, 6, 7], [0, 3, 2, 1], [1, 2, 6, 5], [0, 4, 7, 3], [2, 3, 7, 6], [0, 1, 5, 4]]
objects:
  - {prototype: box, position: [0, 0, 10], angles: [2.8, 33.7, 61.9]}
  - {prototype: box, position: [40, 0, 10], angles: [-47.3, 8.4, 118.1]}
  - {prototype: box, position: [0, 40, 200], angles: [171.2, -84.4, 5.1]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [0.1, -0.1, 0], direction: [0, 0, 1]}
  - {origin: [-10, 0.05, 10.1], direction: [1, 0, 0]}
  - {origin: [0, -10, 9.9], direction: [0.01, 1, 0.02]}
  - {origin: [40, 0, 0], direction: [0, 0, 1]}
  - {origin: [30, 0.1, 0], direction: [1, 0, 1]}
  - {origin: [40.05, -12, 10], direction: [0, 1, 0]}
  - {origin: [0, 40, 0], direction: [0, 0, 1]}
  - {origin: [0.05, 39.9, 100], direction: [0, 0, 1]}
  - {origin: [-20, 40, 200], direction: [1, 0, 0.001]}
