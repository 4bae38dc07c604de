// Arithmetic core of block ROM: the sin/cos source that MTR2 reads. Either ideal (sin/cos of the
// angle in degrees, exact to double precision, with exact values at multiples of 90 degrees) or a
// table of `entries` words over the full circle, an angle reading its nearest node, each word
// rounded to `word_frac_bits` fractional bits with SystemC's sc_fix.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "datapath/rom_config.h"

namespace raycross {

struct SinCos {
  double sin = 0.0;
  double cos = 0.0;
};

// std::fmod(degrees, 360) bit for bit, without the call for an angle already inside (-360, 360)
// (fmod returns such an x itself, exactly): most angles are, and the ROM reads three an object.
// Whether a read of the ROM rounds through SystemC's fixed-point types: an interpolating table
// with fractional bits rounds each interpolated word with sc_fix. Those types share one
// allocator and one context between all their values, so such reads are not safe in two
// threads at once; every other ROM's read is a pure function of the angle.
inline bool rom_reads_use_fixed_point(const RomConfig& rom) {
  return rom.values == RomValues::table && rom.linear && rom.word_frac_bits > 0;
}

inline double fmod_360(double degrees) {
  return std::fabs(degrees) < 360.0 ? degrees : std::fmod(degrees, 360.0);
}

// std::nearbyint(x) bit for bit in the default rounding mode (to nearest, ties to even), without
// the call: glibc's nearbyint saves and restores the floating-point environment, and the ROM
// rounds three angles an object. Adding and taking away 2^52 leaves no bits below the unit, so
// the addition itself rounds; copysign keeps nearbyint's zero of x's sign.
inline double round_half_even(double x) {
  constexpr double k = 4503599627370496.0;  // 2^52: every double from here on is an integer
  if (!(std::fabs(x) < k)) return x;        // an integer already, an infinity or a NaN
  return std::copysign(x >= 0.0 ? (x + k) - k : (x - k) + k, x);
}

// sin and cos of an angle in degrees, reduced exactly to [0, 90) so that sin(180) == 0 and
// cos(90) == 0 hold bit for bit (std::sin(M_PI) does not).
SinCos sincos_degrees(double degrees);

class SinCosRom {
 public:
  explicit SinCosRom(const RomConfig& config);

  // Table index an angle reads: round(angle / 360 * entries) wrapped into [0, entries).
  // Inline, with read(): every object reads three angles, and the call cost as much as the
  // arithmetic.
  std::uint32_t index_of(double degrees) const {
    const double n = static_cast<double>(m_table.size());
    const double turns = fmod_360(degrees) / 360.0;  // (-1, 1)
    double idx = round_half_even(turns * n);
    if (!(std::fabs(idx) < n)) idx = std::fmod(idx, n);  // fmod(x, n) == x for |x| < n
    if (idx < 0) idx += n;
    return static_cast<std::uint32_t>(idx);
  }
  // With linear interpolation: the lower node and the fraction of the step beyond it, in
  // [0, 1); an angle on a node has fraction 0 and reads that node's words unchanged.
  std::uint32_t lower_node(double degrees, double& fraction) const;
  bool linear() const { return m_linear; }
  SinCos read(double degrees) const {
    if (!m_ideal && !m_linear) return m_table[index_of(degrees)];
    return read_computed(degrees);
  }

  bool ideal() const { return m_ideal; }
  std::uint32_t entries() const { return static_cast<std::uint32_t>(m_table.size()); }
  // Step between table nodes in degrees (0 for the ideal ROM).
  double step_degrees() const;

 private:
  SinCos read_computed(double degrees) const;  // the ideal ROM's, or an interpolated word
  bool m_ideal;
  bool m_linear = false;
  int m_word_frac_bits = 0;
  std::vector<SinCos> m_table;
};

}  // namespace raycross
