# 4 faces: one object, a regular tetrahedron (4 triangles),
# at the origin turned by angles [20, 30, 10], seen by a 16 x 12 camera from z = -6.
# Face counts for timing runs: max_faces = 4. The double-precision reference finds about
# 25 of the 192 pixels hitting the object; a ray from the eye along +z through its centre
# would enter face 0 at t = 5.168389.
prototypes:
  tetrahedron:
    vertices:
      - [1, 1, 1]
      - [1, -1, -1]
      - [-1, 1, -1]
      - [-1, -1, 1]
    faces:
      - [2, 0, 1]
      - [1, 0, 3]
      - [3, 0, 2]
      - [2, 1, 3]
objects:
  - {prototype: tetrahedron, position: [0, 0, 0], angles: [20, 30, 10]}
camera: {eye: [0, 0, -6], look_at: [0, 0, 0], up: [0, 1, 0], fov_deg: 40, width: 16, height: 12}
