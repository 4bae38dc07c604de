#include "import/convex_hull.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

namespace raycross {

namespace {

struct Facet {
  glm::dvec3 normal;      // outward unit normal
  double offset;          // normal . x + offset = 0 on the facet's plane
  std::vector<int> loop;  // input point indices, counter-clockwise from outside
};

glm::dvec3 newell(const std::vector<glm::dvec3>& p, const std::vector<int>& loop) {
  glm::dvec3 n(0.0);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const glm::dvec3& a = p[loop[i]];
    const glm::dvec3& b = p[loop[(i + 1) % loop.size()]];
    n +=
        glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  return n;
}

// Qhull's facets with their loops, or the first line of its message.
std::vector<Facet> qhull_facets(const std::vector<glm::dvec3>& points, std::string& error) {
  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const glm::dvec3& p : points) coords.insert(coords.end(), {p.x, p.y, p.z});
  // Qhull writes its diagnostics to a stream; they are kept for the message, never printed.
  char* message = nullptr;
  std::size_t message_size = 0;
  FILE* err = open_memstream(&message, &message_size);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, err);
  // Default options: Qhull merges facets that its own precision cannot separate, and keeps the
  // input points as they are (no joggle).
  char options[] = "qhull Pp";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                  options, nullptr, err);
  std::vector<Facet> facets;
  if (status == 0) {
    facetT* facet;
    FORALLfacets {
      Facet f;
      f.normal = {facet->normal[0], facet->normal[1], facet->normal[2]};
      f.offset = facet->offset;
      setT* vertices = qh_facet3vertex(qh, facet);
      vertexT *vertex, **vertexp;
      FOREACHvertex_(vertices) f.loop.push_back(qh_pointid(qh, vertex->point));
      qh_settempfree(qh, &vertices);
      if (glm::dot(newell(points, f.loop), f.normal) < 0.0)
        std::reverse(f.loop.begin(), f.loop.end());
      facets.push_back(std::move(f));
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(err);
  if (status != 0) {
    std::string text = message != nullptr ? std::string(message, message_size) : std::string();
    // "QH6154 Qhull precision error: initial simplex is flat ..." -> its first line.
    const std::size_t eol = text.find('\n');
    error = "Qhull: " + (eol == std::string::npos ? text : text.substr(0, eol));
  }
  std::free(message);
  return facets;
}

// The boundary of a group of facets as one loop, or empty when it is not a single cycle.
std::vector<int> boundary_loop(const std::vector<Facet>& facets, const std::vector<int>& group) {
  std::map<std::pair<int, int>, int> inside;  // directed edges of the group's loops
  for (int f : group) {
    const std::vector<int>& l = facets[f].loop;
    for (std::size_t i = 0; i < l.size(); ++i) ++inside[{l[i], l[(i + 1) % l.size()]}];
  }
  std::map<int, int> next;
  for (const auto& [edge, count] : inside) {
    if (inside.count({edge.second, edge.first}) != 0) continue;  // shared within the group
    if (count != 1 || !next.emplace(edge.first, edge.second).second) return {};
  }
  if (next.size() < 3) return {};
  // Start at the first facet's first boundary vertex, so the loop's order is the facets'.
  int start = -1;
  for (int v : facets[group[0]].loop)
    if (next.count(v) != 0) {
      start = v;
      break;
    }
  if (start < 0) return {};
  std::vector<int> loop;
  int v = start;
  do {
    loop.push_back(v);
    const auto it = next.find(v);
    if (it == next.end() || loop.size() > next.size()) return {};
    v = it->second;
  } while (v != start);
  if (loop.size() != next.size()) return {};  // more than one cycle
  return loop;
}

}  // namespace

ConvexHull convex_hull(const std::vector<glm::dvec3>& points) {
  ConvexHull hull;
  if (points.size() < 4) {
    hull.error = "it has " + std::to_string(points.size()) + " vertices; a solid needs at least 4";
    return hull;
  }
  glm::dvec3 lo = points[0], hi = points[0];
  for (const glm::dvec3& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double size = glm::length(hi - lo);
  const std::vector<Facet> facets = qhull_facets(points, hull.error);
  if (!hull.error.empty()) return hull;
  hull.facets = facets.size();
  const double tol = kCoplanarTolerance * size;

  std::map<std::pair<int, int>, int> owner;  // directed edge -> its facet
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const std::vector<int>& l = facets[f].loop;
    for (std::size_t i = 0; i < l.size(); ++i)
      owner[{l[i], l[(i + 1) % l.size()]}] = static_cast<int>(f);
  }
  const auto within = [&](const Facet& seed, const Facet& f) {
    if (glm::dot(seed.normal, f.normal) <= 0.0) return false;
    for (int v : f.loop)
      if (std::abs(glm::dot(seed.normal, points[v]) + seed.offset) > tol) return false;
    return true;
  };

  // Grow each face from its first facet (Qhull's order) across shared edges, every facet
  // tested against the seed's plane, so that no chain of slightly bent facets merges.
  std::vector<int> group_of(facets.size(), -1);
  std::vector<std::vector<int>> loops;
  for (std::size_t s = 0; s < facets.size(); ++s) {
    if (group_of[s] >= 0) continue;
    std::vector<int> group{static_cast<int>(s)};
    group_of[s] = static_cast<int>(loops.size());
    for (std::size_t k = 0; k < group.size(); ++k) {
      const std::vector<int>& l = facets[group[k]].loop;
      for (std::size_t i = 0; i < l.size(); ++i) {
        const auto it = owner.find({l[(i + 1) % l.size()], l[i]});
        if (it == owner.end() || group_of[it->second] >= 0) continue;
        if (!within(facets[s], facets[it->second])) continue;
        group_of[it->second] = group_of[s];
        group.push_back(it->second);
      }
    }
    std::vector<int> loop = group.size() == 1 ? facets[s].loop : boundary_loop(facets, group);
    if (loop.empty()) {
      // Not one cycle (cannot happen on a convex surface; kept safe): the facets stay apart.
      for (int f : group) loops.push_back(facets[f].loop);
      continue;
    }
    loops.push_back(std::move(loop));
  }

  std::map<int, int> index;  // input point -> hull vertex, in order of first use
  for (const std::vector<int>& loop : loops) {
    std::vector<int> face;
    for (int p : loop) {
      const auto [it, inserted] = index.emplace(p, static_cast<int>(hull.vertices.size()));
      if (inserted) hull.vertices.push_back(points[p]);
      face.push_back(it->second);
    }
    hull.faces.push_back(std::move(face));
  }
  return hull;
}

}  // namespace raycross
