// Transactions carried by the FIFOs between blocks. They name the ray and object by index into
// the scene (which every block reads), so a transaction stays a few words.
#pragma once

#include <cstdint>
#include <ostream>

#include "datapath/cr_core.h"
#include "datapath/mtr2_core.h"
#include "datapath/to_core.h"

namespace raycross {

// One object of one group for one ray, as the distributor hands it to a lane.
struct ObjectJob {
  std::uint32_t ray = 0;
  std::uint32_t object = 0;
  std::uint64_t group = 0;  // global group sequence number over all rays
  bool held = false;        // object_stationary: the lane holds the object and its matrix
};

// MTR2 -> TO.
struct MatrixJob {
  ObjectJob job;
  RotationMatrix d;
};

// TO -> CR.
struct LocalRayJob {
  ObjectJob job;
  LocalRay ray;
};

// CR -> comparator.
struct CrossingJob {
  ObjectJob job;
  Crossing result;
};

// sc_fifo<T> needs operator<< (its print() and dump()).
inline std::ostream& operator<<(std::ostream& os, const ObjectJob& j) {
  return os << "{ray " << j.ray << ", object " << j.object << ", group " << j.group << "}";
}
inline std::ostream& operator<<(std::ostream& os, const MatrixJob& m) { return os << m.job; }
inline std::ostream& operator<<(std::ostream& os, const LocalRayJob& l) { return os << l.job; }
inline std::ostream& operator<<(std::ostream& os, const CrossingJob& r) {
  return os << r.job << (r.result.cross ? " cross" : " miss");
}

}  // namespace raycross
