// CROSS's comparator: keeps the nearest crossed object of a ray over its groups (minimum t0,
// lowest object index on a tie) and counts the objects crossed.
//
// Timing contract (C = comparator latency):
// - sequential: the group's results are read in lane order, each taking C cycles against the
//   running minimum (which already holds the earlier groups' minimum); a group of n results
//   is resolved n*C cycles after its first result is available, if the rest keep up.
// - tree: a pipelined tree over kpr inputs plus the merge with the earlier groups, latency
//   (ceil(log2 kpr) + 1)*C from the group's last result, accepting one group per cycle.
// A resolved group frees a slot of `cross.groups_in_flight`; the last group of a ray emits the
// ray's result. A scene without objects has no groups (K_gr = 0): every ray is a miss as soon as
// D1 has found so, `cross.d1_latency` cycles into the run.
#pragma once

#include <memory>
#include <vector>

#include <systemc>

#include "architecture/dispatch_order.h"
#include "datapath/comparator_core.h"
#include "model/block_stats.h"
#include "model/fifo.h"
#include "model/model_context.h"
#include "model/resource_reporter.h"
#include "model/transactions.h"

namespace raycross {

// The model's output: one result per ray and the cycle it was resolved.
struct RayOutcomes {
  std::vector<NearestHit> results;
  std::vector<Cycles> resolved_at;
  std::size_t resolved = 0;
  Cycles last_cycle = 0;
};

class Comparator : public sc_core::sc_module, public ResourceReporter {
 public:
  Comparator(sc_core::sc_module_name name, const ModelContext& ctx,
             sc_core::sc_semaphore* group_slots, RayOutcomes& outcomes);

  sc_core::sc_vector<sc_core::sc_fifo_in<CrossingJob>> result_in;
  BlockStats stats;
  ResourceCount resources() const override {
    return comparator_resources(m_ctx.config, m_ctx.plan);
  }

 private:
  struct GroupMin {
    std::uint32_t ray = 0;
    bool last_of_ray = false;
    NearestHit best;
    Cycles ready = 0;
  };

  void sequential_thread();
  void sequential_method();  // untraced: the same comparator as a method process
  void tree_collect_thread();
  void tree_merge_thread();
  void end_of_elaboration() override;
  CrossingJob take(std::size_t lane, std::uint32_t ray, std::uint64_t object);
  void check(const CrossingJob& r, std::size_t lane, std::uint32_t ray, std::uint64_t object);
  void group_resolved(std::uint32_t ray, bool last_of_ray, const NearestHit& best);
  // Ahead of the kernel's time: resolved in cycle `at`.
  void group_resolved(std::uint32_t ray, bool last_of_ray, const NearestHit& best, Cycles at);
  void resolve_without_groups();
  void show(const NearestHit& best);

  const ModelContext& m_ctx;
  sc_core::sc_semaphore* m_group_slots;
  RayOutcomes& m_outcomes;
  Fifo<GroupMin> m_tree;  // groups inside the tree
  // The sequential method's state: the group it is comparing, the next lane to take, the cycle
  // the last compare is done, and each ray's best so far.
  struct Sequence {
    Sequence(const Config& config, std::uint64_t rays, std::uint64_t groups)
        : order(config, rays, groups), best(order.batch()) {}
    DispatchOrder order;
    std::vector<NearestHit> best;
    GroupVisit visit;
    bool in_group = false;
    std::uint64_t first = 0, n = 0, next = 0;
    Cycles done = 0;
  };
  std::unique_ptr<Sequence> m_sequence;
  std::vector<Fifo<CrossingJob>*> m_ahead_in;  // the lanes' results, when read ahead
  std::uint64_t m_groups_resolved = 0;
  Traced<std::int64_t> m_group;
  Traced<double> m_best_t;
  Traced<std::int64_t> m_best_object;
  Traced<std::int64_t> m_hits;
};

}  // namespace raycross
