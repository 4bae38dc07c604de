#include "memory/record_layout.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "architecture/resources.h"
#include "datapath/number_format.h"
#include "util/input_error.h"

namespace raycross {

namespace {

bool rom_index_angles(const Config& c) {
  // A nearest-node table reads only its nodes: the index is all the ROM needs.
  return c.rom.values == RomValues::table && !c.rom.linear;
}

}  // namespace

int record_format_bits(FormatKind format) {
  switch (format) {
    case FormatKind::fp64: return 64;
    case FormatKind::fp32: return 32;
    case FormatKind::fp16:
    case FormatKind::bf16: return 16;
    case FormatKind::fixed: break;
  }
  return 64;
}

RecordLayout record_layout(const Config& config, const ElaborationPlan& plan) {
  RecordLayout l;
  const int value_bits = record_format_bits(config.memory.record_format);
  l.position_bits = plan.to == ToForm::none ? 0 : value_bits;
  if (plan.mtr2) {
    l.angles_as_rom_index = rom_index_angles(config);
    l.angle_bits =
        l.angles_as_rom_index
            ? static_cast<int>(index_bits(static_cast<std::uint64_t>(config.rom.entries)))
            : value_bits;
  }
  // One prototype needs no index at all (index_bits counts at least one bit).
  l.prototype_bits = plan.prototypes <= 1 ? 0 : static_cast<int>(index_bits(plan.prototypes));
  l.plane_bits = config.memory.geometry == GeometryMode::owned ? value_bits : 0;
  return l;
}

std::vector<Elision> record_elisions(const Config& config, const ElaborationPlan& plan) {
  std::vector<Elision> out;
  if (config.memory.kind != MemoryKind::dram || !plan.pruned) return out;
  const std::string record = "top.fetch.record";
  if (!plan.mtr2)
    out.push_back({record + ".angles", "record",
                   "every object's matrix is the same constant: the record carries no angles"});
  if (plan.to == ToForm::none)
    out.push_back(
        {record + ".position", "record", "every position is zero: the record carries no position"});
  if (plan.prototypes <= 1)
    out.push_back(
        {record + ".prototype", "record", "one prototype: the record carries no prototype index"});
  if (!plan.fetch)
    out.push_back({"top.fetch", "record",
                   "every record is empty (no angles, position or prototype index to carry): "
                   "nothing to fetch, so no fetch unit and no memory request"});
  return out;
}

std::vector<std::uint64_t> record_offsets(const RecordLayout& layout, const Scene& scene) {
  std::vector<std::uint64_t> offset(scene.objects.size() + 1, 0);
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    offset[k + 1] =
        offset[k] + layout.bytes(scene.prototypes[scene.objects[k].prototype].faces.size());
  return offset;
}

Scene stored_scene(const Scene& scene, const Config& config) {
  const FormatKind f = config.memory.record_format;
  if (f == FormatKind::fp64) return scene;
  NumberFormat format;
  format.kind = f;
  const auto round = [&](double x) { return round_to(format, x); };
  const auto round3 = [&](glm::dvec3 v) { return glm::dvec3(round(v.x), round(v.y), round(v.z)); };
  Scene s = scene;
  const bool keep_angles = rom_index_angles(config);
  for (Object& o : s.objects) {
    o.position = round3(o.position);
    if (!keep_angles) o.angles_deg = round3(o.angles_deg);
  }
  if (config.memory.geometry == GeometryMode::owned)
    for (Prototype& p : s.prototypes)
      for (Face& face : p.faces) {
        face.normal = round3(face.normal);
        face.d = round(face.d);
      }
  return s;
}

void check_record_buffer(const Config& config, const Scene& scene, const RecordLayout& layout) {
  if (config.memory.kind != MemoryKind::dram) return;
  const std::uint64_t burst = static_cast<std::uint64_t>(config.memory.burst);
  std::uint64_t widest = 0;
  for (const Prototype& p : scene.prototypes)
    widest = std::max(widest, layout.bytes(p.faces.size()));
  // A record may straddle one burst boundary more than its length needs.
  const std::uint64_t spans = (widest + burst - 1) / burst + 1;
  const std::uint64_t bursts = static_cast<std::uint64_t>(config.memory.buffer) / burst;
  if (bursts > spans) return;
  std::ostringstream msg;
  msg << "memory.buffer " << config.memory.buffer << " holds " << bursts << " bursts of " << burst
      << " bytes, but this scene's largest record (" << widest << " bytes) can span " << spans
      << ": the buffer must hold at least " << (spans + 1) * burst << " bytes";
  const InputLocation at = config.memory.buffer_at.file.empty() ? InputLocation{config.file, 0}
                                                                : config.memory.buffer_at;
  throw InputError(at, msg.str());
}

}  // namespace raycross
