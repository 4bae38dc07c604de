# 12 faces: one object, a regular dodecahedron (12 pentagons,
# golden-ratio coordinates rounded to double),
# at the origin turned by angles [20, 30, 10], seen by a 16 x 12 camera from z = -6.
# Face counts for timing runs: max_faces = 12. The double-precision reference finds about
# 62 of the 192 pixels hitting the object; a ray from the eye along +z through its centre
# would enter face 9 at t = 4.607407.
prototypes:
  dodecahedron:
    vertices:
      - [-1, -1, -1]
      - [-1, -1, 1]
      - [-1, 1, -1]
      - [-1, 1, 1]
      - [1, -1, -1]
      - [1, -1, 1]
      - [1, 1, -1]
      - [1, 1, 1]
      - [0, -0.6180339887498948, -1.618033988749895]
      - [-0.6180339887498948, -1.618033988749895, 0]
      - [-1.618033988749895, 0, -0.6180339887498948]
      - [0, -0.6180339887498948, 1.618033988749895]
      - [-0.6180339887498948, 1.618033988749895, 0]
      - [-1.618033988749895, 0, 0.6180339887498948]
      - [0, 0.6180339887498948, -1.618033988749895]
      - [0.6180339887498948, -1.618033988749895, 0]
      - [1.618033988749895, 0, -0.6180339887498948]
      - [0, 0.6180339887498948, 1.618033988749895]
      - [0.6180339887498948, 1.618033988749895, 0]
      - [1.618033988749895, 0, 0.6180339887498948]
    faces:
      - [13, 10, 0, 9, 1]
      - [14, 8, 0, 10, 2]
      - [15, 9, 0, 8, 4]
      - [3, 13, 1, 11, 17]
      - [5, 11, 1, 9, 15]
      - [3, 12, 2, 10, 13]
      - [6, 14, 2, 12, 18]
      - [18, 12, 3, 17, 7]
      - [5, 15, 4, 16, 19]
      - [6, 16, 4, 8, 14]
      - [17, 11, 5, 19, 7]
      - [19, 16, 6, 18, 7]
objects:
  - {prototype: dodecahedron, position: [0, 0, 0], angles: [20, 30, 10]}
camera: {eye: [0, 0, -6], look_at: [0, 0, 0], up: [0, 1, 0], fov_deg: 40, width: 16, height: 12}
