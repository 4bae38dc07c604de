# The paper's experiment (Fig. 6 and 7): a database of 5 million objects of one face count,
# traced by one ray. The objects are built-in prototypes (facesN: docs/scenes.md) placed at
# random in a slab in front of the ray, at random orientations; a sweep varies
# objects.generate.faces (4, 8, 12, 24, 36) and the config's kpr.
objects:
  generate:
    count: 5000000
    seed: 2017
    faces: 36
    position: {min: [-2000, -2000, 10], max: [2000, 2000, 4010]}
    angles: {min: [0, 0, 0], max: [360, 360, 360]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
