# The reuse study (docs/memory.md): 100,000 objects of 12 faces in the paper's slab, seen by a
# 16 x 16 camera, so that a ray batch R of up to 256 rays shares one fetch of every group.
objects:
  generate:
    count: 100000
    seed: 2017
    faces: 12
    position: {min: [-2000, -2000, 10], max: [2000, 2000, 4010]}
    angles: {min: [0, 0, 0], max: [360, 360, 360]}
camera: {eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], fov_deg: 60, width: 16, height: 16}
