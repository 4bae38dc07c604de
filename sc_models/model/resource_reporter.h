// A block that reports the hardware it holds, so that a walk of the elaborated hierarchy can be
// checked against the plan's resource count (resources.h).
#pragma once

#include "architecture/resources.h"

namespace raycross {

class ResourceReporter {
 public:
  virtual ~ResourceReporter() = default;
  virtual ResourceCount resources() const = 0;
};

}  // namespace raycross
