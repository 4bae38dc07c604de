// Block CR: the per-face plane test of docs/format.md §1 on the ray in object coordinates, giving
// cross, the entry face gin, t0 and whether the origin is inside.
//
// Timing contract (F = the object's face count, L = cr_face() = P0BL + A1 + DIV + CMP):
// - sequential (the paper's design): each face in turn takes L cycles, then one compare decides:
//   latency = interval = F*L + CMP.
// - pipelined: one face enters per cycle after a fill of L: latency = L + (F - 1) + CMP, and the
//   next object enters F cycles after the previous one.
//
// Fed by TO (In = LocalRayJob) or, when TO is elided because every pose is the identity,
// straight from the lane's job FIFO with the ray as it is (In = ObjectJob).
#pragma once

#include <algorithm>

#include "datapath/datapath.h"
#include "model/blocks/lane_block.h"
#include "model/resource_reporter.h"
#include "model/transactions.h"

namespace raycross {

// Most objects a pipelined CR holds at once (latency / interval, largest for few faces).
std::size_t cr_pipeline_slots(const ModelContext& ctx);

template <class In>
class CrBlock : public LaneBlock<CrBlock<In>, In, CrossingJob>, public ResourceReporter {
  using Base = LaneBlock<CrBlock<In>, In, CrossingJob>;
  friend Base;

 public:
  CrBlock(sc_core::sc_module_name name, const ModelContext& ctx, bool traced)
      : Base(name, ctx, ctx.config.cr.timing == CrTiming::pipelined, cr_pipeline_slots(ctx),
             traced) {}

  ResourceCount resources() const override {
    return cr_resources(this->m_ctx.config, this->m_ctx.plan);
  }

 private:
  static const ObjectJob& job(const LocalRayJob& l) { return l.job; }
  static const ObjectJob& job(const ObjectJob& j) { return j; }
  static LocalRay local(const LocalRayJob& l, const ModelContext&) { return l.ray; }
  static LocalRay local(const ObjectJob& j, const ModelContext& ctx) {
    const Ray& ray = ctx.scene.rays[j.ray];
    return {ray.origin, ray.direction};  // CR rounds it into its format
  }

  typename Base::Timed process(const In& input) {
    const ModelContext& ctx = this->m_ctx;
    const ObjectJob& j = job(input);
    const Prototype& proto = ctx.scene.prototypes[ctx.scene.objects[j.object].prototype];
    const auto faces = static_cast<std::uint32_t>(proto.faces.size());
    const LocalRay ray = local(input, ctx);
    const Crossing result = with_datapath(ctx.datapath, [&](const auto& s) {
      return cr_in_datapath(s.plane, s.divider, proto, ray);
    });
    return {{j, result}, ctx.timing.cr_latency(faces), ctx.timing.cr_interval(faces)};
  }
};

using Cr = CrBlock<LocalRayJob>;      // after TO
using CrDirect = CrBlock<ObjectJob>;  // TO elided: the ray as it is

}  // namespace raycross
