# 24 faces: one object, a 12-gon bipyramid (24 triangles),
# at the origin turned by angles [20, 30, 10], seen by a 16 x 12 camera from z = -6.
# Face counts for timing runs: max_faces = 24. The double-precision reference finds about
# 20 of the 192 pixels hitting the object; a ray from the eye along +z through its centre
# would enter face 23 at t = 5.182064.
prototypes:
  bipyramid12:
    vertices:
      - [1, 0, 0]
      - [0.8660254037844387, 0.5, 0]
      - [0.5, 0.8660254037844386, 0]
      - [0, 1, 0]
      - [-0.5, 0.8660254037844387, 0]
      - [-0.8660254037844387, 0.5, 0]
      - [-1, 0, 0]
      - [-0.8660254037844388, -0.5, 0]
      - [-0.5, -0.8660254037844384, 0]
      - [0, -1, 0]
      - [0.5, -0.8660254037844386, 0]
      - [0.8660254037844384, -0.5, 0]
      - [0, 0, 1.25]
      - [0, 0, -1.25]
    faces:
      - [12, 0, 1]
      - [13, 1, 0]
      - [12, 1, 2]
      - [13, 2, 1]
      - [12, 2, 3]
      - [13, 3, 2]
      - [12, 3, 4]
      - [13, 4, 3]
      - [12, 4, 5]
      - [13, 5, 4]
      - [12, 5, 6]
      - [13, 6, 5]
      - [12, 6, 7]
      - [13, 7, 6]
      - [12, 7, 8]
      - [13, 8, 7]
      - [12, 8, 9]
      - [13, 9, 8]
      - [12, 9, 10]
      - [13, 10, 9]
      - [12, 10, 11]
      - [13, 11, 10]
      - [12, 11, 0]
      - [13, 0, 11]
objects:
  - {prototype: bipyramid12, position: [0, 0, 0], angles: [20, 30, 10]}
camera: {eye: [0, 0, -6], look_at: [0, 0, 0], up: [0, 1, 0], fov_deg: 40, width: 16, height: 12}
