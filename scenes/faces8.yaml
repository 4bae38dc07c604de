# 8 faces: one object, a regular octahedron (8 triangles),
# at the origin turned by angles [20, 30, 10], seen by a 16 x 12 camera from z = -6.
# Face counts for timing runs: max_faces = 8. The double-precision reference finds about
# 13 of the 192 pixels hitting the object; a ray from the eye along +z through its centre
# would enter face 3 at t = 5.334776.
prototypes:
  octahedron:
    vertices:
      - [1, 0, 0]
      - [-1, 0, 0]
      - [0, 1, 0]
      - [0, -1, 0]
      - [0, 0, 1]
      - [0, 0, -1]
    faces:
      - [4, 0, 2]
      - [2, 0, 5]
      - [3, 0, 4]
      - [5, 0, 3]
      - [2, 1, 4]
      - [5, 1, 2]
      - [4, 1, 3]
      - [3, 1, 5]
objects:
  - {prototype: octahedron, position: [0, 0, 0], angles: [20, 30, 10]}
camera: {eye: [0, 0, -6], look_at: [0, 0, 0], up: [0, 1, 0], fov_deg: 40, width: 16, height: 12}
