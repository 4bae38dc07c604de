// The convex hull of a point set as a polyhedron of the scene format: Qhull (the reentrant C
// library, libqhull_r) finds the hull, and adjacent facets that lie in one plane within
// kCoplanarTolerance are merged into one polygonal face, so a box has 6 faces, not 12. Faces
// are loops of vertex indices, counter-clockwise seen from outside, and every directed edge of
// one face is the reverse of an edge of exactly one other (the closed surface the scene loader
// requires).
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace raycross {

// Facets merge when every vertex of the merged face lies within this fraction of the hull's
// size (bounding-box diagonal) of one plane. The scene loader accepts faces planar to 1e-9 of a
// prototype's size (docs/format.md §2); a quarter of that leaves room for the plane the loader
// fits through the merged loop, which is not the one the merge was tested against.
constexpr double kCoplanarTolerance = 2.5e-10;

struct ConvexHull {
  std::vector<glm::dvec3> vertices;     // the hull's vertices, a subset of the input points
  std::vector<std::vector<int>> faces;  // loops into `vertices`, counter-clockwise from outside
  std::size_t facets = 0;               // Qhull's facets before the coplanar merge
  std::string error;                    // why there is no hull (flat or too few points); else empty
};

// The hull of `points` (any number, duplicates allowed). Deterministic: the same points in the
// same order give the same faces in the same order.
ConvexHull convex_hull(const std::vector<glm::dvec3>& points);

}  // namespace raycross
