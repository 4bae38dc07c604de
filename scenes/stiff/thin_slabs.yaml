# Thin slabs (0.002 thick) at growing distance: 10, 1e3, 1e5 along z.
prototypes:
  slab:
    vertices: [[-1, -1, -0.001], [1, -1, -0.001], [1, 1, -0.001], [-1, 1, -0.001],
               [-1, -1, 0.001], [1, -1, 0.001], [1, 1, 0.001], [-1, 1, 0.001]]
    faces: [[4, 5, 6, 7], [0, 3, 2, 1], [1, 2, 6, 5], [0, 4, 7, 3], [2, 3, 7, 6], [0, 1, 5, 4]]
objects:
  - {prototype: slab, position: [0, 0, 10]}
  - {prototype: slab, position: [10, 0, 1000]}
  - {prototype: slab, position: [20, 0, 100000]}
rays:
  - {origin: [0.3, 0.2, 0], direction: [0, 0, 1]}
  - {origin: [10.3, 0.2, 0], direction: [0, 0, 1]}
  - {origin: [20.3, 0.2, 0], direction: [0, 0, 1]}
  - {origin: [0, 0, 0], direction: [0.0203, 0.000002, 1]}   # oblique onto the far slab
