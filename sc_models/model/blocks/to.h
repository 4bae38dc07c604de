// Block TO (CC + CCV1): moves the ray into object coordinates, o = D (O - P), v = D V.
//
// Timing contract. Latency to() = A1 + P0BL = A1 + (M1 + 2*A1): the subtraction O - P, then the
// six dot products of CC and CCV1 in parallel. Not pipelined by default; `to.pipelined`
// accepts one object per cycle.
//
// Built in one of three ways (elaboration.h): after MTR2, reading its matrix (In = MatrixJob);
// with MTR2 elided, straight from the lane's job FIFO with the scene's constant D
// (In = ObjectJob); or, when that D is the identity, as O - P alone (latency A1).
#pragma once

#include "datapath/datapath.h"
#include "model/blocks/lane_block.h"
#include "model/resource_reporter.h"
#include "model/transactions.h"

namespace raycross {

template <class In>
class ToBlock : public LaneBlock<ToBlock<In>, In, LocalRayJob>, public ResourceReporter {
  using Base = LaneBlock<ToBlock<In>, In, LocalRayJob>;
  friend Base;

 public:
  ToBlock(sc_core::sc_module_name name, const ModelContext& ctx, bool traced)
      : Base(name, ctx, ctx.config.to.pipelined,
             static_cast<std::size_t>(ctx.timing.to_latency()) + 1, traced) {}

  ResourceCount resources() const override {
    return to_resources(this->m_ctx.config, this->m_ctx.plan.to);
  }

 private:
  static const RotationMatrix& matrix(const MatrixJob& m, const ModelContext&) { return m.d; }
  static const RotationMatrix& matrix(const ObjectJob&, const ModelContext& ctx) {
    return *ctx.plan.constant_matrix;
  }
  static const ObjectJob& job(const MatrixJob& m) { return m.job; }
  static const ObjectJob& job(const ObjectJob& j) { return j; }

  typename Base::Timed process(const In& input) {
    const ModelContext& ctx = this->m_ctx;
    const ObjectJob& j = job(input);
    const Ray& ray = ctx.scene.rays[j.ray];
    const Object& obj = ctx.scene.objects[j.object];
    const Cycles latency = ctx.timing.to_latency();
    // With D = I (and the plan's conditions) the rotation returns its input bit for bit.
    const LocalRay local = with_datapath(ctx.datapath, [&](const auto& s) -> LocalRay {
      const auto& a = s.transform;
      if (ctx.plan.to == ToForm::translate) {
        const glm::dvec3 o = in3(a, ray.origin), p = in3(a, obj.position);
        return {{a.sub(o.x, p.x), a.sub(o.y, p.y), a.sub(o.z, p.z)}, in3(a, ray.direction)};
      }
      return to_transform(a, matrix(input, ctx), ray.origin, ray.direction, obj.position);
    });
    return {{j, local}, latency, ctx.config.to.pipelined ? 1 : latency};
  }
};

using To = ToBlock<MatrixJob>;          // after MTR2
using ToConstant = ToBlock<ObjectJob>;  // MTR2 elided: the scene's constant D

}  // namespace raycross
