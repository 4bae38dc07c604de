// An object's record as the memory holds it (docs/memory.md, "Records"): its position, its three
// angles and its prototype's index, each field only where the elaboration plan needs it, and in
// `owned` geometry its prototype's face planes. Fields are packed to bits; a record takes whole
// bytes, and the records of one pass lie back to back.
#pragma once

#include <cstdint>
#include <vector>

#include "architecture/elaboration.h"
#include "input/config.h"

namespace raycross {

struct RecordLayout {
  int position_bits = 0;  // per coordinate; 0 when TO reads no position (all zero)
  int angle_bits = 0;     // per angle; 0 without MTR2 (one constant matrix)
  bool angles_as_rom_index = false;
  int prototype_bits = 0;  // 0 with one prototype
  int plane_bits = 0;      // per plane value (normal x, y, z and d); 0 in instanced geometry

  // Bits of the pose fields and the prototype index (faces aside).
  std::uint64_t fixed_bits() const {
    return 3u * static_cast<std::uint64_t>(position_bits) +
           3u * static_cast<std::uint64_t>(angle_bits) + static_cast<std::uint64_t>(prototype_bits);
  }
  // No field at all: the scene left the record nothing to carry (record_elisions).
  bool empty() const { return fixed_bits() == 0 && plane_bits == 0; }
  std::uint64_t bytes(std::size_t faces) const {
    return (fixed_bits() + 4u * faces * static_cast<std::uint64_t>(plane_bits) + 7) / 8;
  }
};

// The fields the built architecture reads (the full one's with --no-prune).
RecordLayout record_layout(const Config& config, const ElaborationPlan& plan);

// The record fields the scene lets the elaboration leave out (with memory.kind dram), in the
// form of stats.json's `elided`; none with --no-prune.
std::vector<Elision> record_elisions(const Config& config, const ElaborationPlan& plan);

// Byte offset of every object's record in one pass, and the pass's length at the back.
std::vector<std::uint64_t> record_offsets(const RecordLayout& layout, const Scene& scene);

// Bits of a stored value in a record format.
int record_format_bits(FormatKind format);

// The scene as its records store it: positions, angles (unless they are ROM indices) and, in
// owned geometry, face planes rounded to memory.record_format. fp64 stores every value as it
// is. The datapath and the reference model read this scene; the exact reference the original.
Scene stored_scene(const Scene& scene, const Config& config);

// The record buffer must hold a record's bursts and one more: InputError at memory.buffer
// otherwise.
void check_record_buffer(const Config& config, const Scene& scene, const RecordLayout& layout);

}  // namespace raycross
