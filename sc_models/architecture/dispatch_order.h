// The order in which CROSS's distributor hands the groups to the lanes, which the comparator,
// the fetch unit and the fast engine follow too (docs/memory.md, "Dataflow").
//
// ray_stationary (the paper): ray after ray, each streams every group. object_stationary with
// a ray batch R: batch after batch of R rays, group after group, each group to every ray of the
// batch in turn, so a group's records are fetched once per batch (`fetch`) and the lanes hold its
// objects, matrices computed, while the batch streams through. A batch is one pass over the
// objects in memory (`pass`).
#pragma once

#include <algorithm>
#include <cstdint>

#include "input/config.h"

namespace raycross {

struct GroupVisit {
  std::uint32_t ray = 0;
  std::uint64_t group = 0;
  std::uint64_t pass = 0;   // the pass over the objects' records this visit belongs to
  bool fetch = true;        // the group's records come from memory (else the lanes hold them)
  bool last_of_ray = true;  // the ray's last group: the ray is resolved after it
};

class DispatchOrder {
 public:
  DispatchOrder(const Config& config, std::uint64_t rays, std::uint64_t groups)
      : m_rays(rays),
        m_groups(groups),
        m_batch(config.dataflow.kind == DataflowKind::object_stationary
                    ? static_cast<std::uint64_t>(config.dataflow.ray_batch)
                    : 1) {}

  // Visits in order; false after the last.
  bool next(GroupVisit& v) {
    if (m_groups == 0 || m_batch_first >= m_rays) return false;
    const std::uint64_t batch_end = std::min(m_rays, m_batch_first + m_batch);
    v.ray = static_cast<std::uint32_t>(m_batch_first + m_in_batch);
    v.group = m_group;
    v.pass = m_batch_first / m_batch;
    v.fetch = m_in_batch == 0;
    v.last_of_ray = m_group + 1 == m_groups;
    if (m_batch_first + ++m_in_batch == batch_end) {
      m_in_batch = 0;
      if (++m_group == m_groups) {
        m_group = 0;
        m_batch_first = batch_end;
      }
    }
    return true;
  }

  // Rays per batch; ray r's slot in a ray buffer of that size is r % batch().
  std::uint64_t batch() const { return m_batch; }

  // Passes over the records: one per batch.
  std::uint64_t passes() const { return m_groups == 0 ? 0 : (m_rays + m_batch - 1) / m_batch; }

 private:
  std::uint64_t m_rays, m_groups, m_batch;
  std::uint64_t m_batch_first = 0, m_in_batch = 0, m_group = 0;
};

}  // namespace raycross
