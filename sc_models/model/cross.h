// Block CROSS: the whole search of one ray over K_ob objects. D1 and the distributor split the
// objects into groups of kpr and feed the lanes (MTR2 -> TO -> CR each); the comparator keeps
// the nearest hit across groups and the hit count. See distributor.h and comparator.h for the
// timing of each part. The lanes built are the plan's (elaboration.h): kpr, or K_ob when the
// scene has fewer objects.
#pragma once

#include <memory>

#include <systemc>

#include "model/blocks/comparator.h"
#include "model/blocks/distributor.h"
#include "model/lane.h"
#include "model/resource_reporter.h"

namespace raycross {

class Cross : public sc_core::sc_module, public ResourceReporter {
 public:
  Cross(sc_core::sc_module_name name, const ModelContext& ctx, Rom* rom, RayOutcomes& outcomes);

  // The constant matrix register when MTR2 is elided but TO still rotates.
  ResourceCount resources() const override;

  std::unique_ptr<sc_core::sc_semaphore> group_slots;  // null: FIFOs alone limit the overlap
  Distributor distributor;
  sc_core::sc_vector<Lane> lanes;
  Comparator comparator;

 private:
  const ModelContext& m_ctx;
};

}  // namespace raycross
