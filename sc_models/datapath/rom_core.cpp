#include "datapath/rom_core.h"

#include <sysc/datatypes/fx/fx.h>
#include <cmath>

namespace raycross {

SinCos sincos_degrees(double degrees) {
  // fmod is exact; each subtraction below is exact by Sterbenz's lemma, so the octant folding
  // adds no rounding and multiples of 90 degrees land exactly on 0.
  double r = fmod_360(degrees);
  if (r < 0) r += 360.0;
  if (r >= 360.0) r = 0.0;  // r + 360 may round up to 360 for tiny negative angles
  int quadrant = 0;
  if (r >= 270.0) {
    quadrant = 3;
    r -= 270.0;
  } else if (r >= 180.0) {
    quadrant = 2;
    r -= 180.0;
  } else if (r >= 90.0) {
    quadrant = 1;
    r -= 90.0;
  }
  constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
  const double s = r == 0.0 ? 0.0 : std::sin(r * kRadPerDeg);
  const double c = r == 0.0 ? 1.0 : std::cos(r * kRadPerDeg);
  switch (quadrant) {
    case 0: return {s, c};
    // 0.0 - x rather than -x: a zero entry stays +0.0, so identity-like matrices carry no -0.0.
    case 1: return {c, 0.0 - s};
    case 2: return {0.0 - s, 0.0 - c};
    default: return {0.0 - c, s};
  }
}

namespace {

double quantise_word(double value, int frac_bits) {
  if (frac_bits == 0) return value;
  // Two integer bits hold [-1, 1] in two's complement; rounding to nearest, saturating.
  const int integer_bits = 2;
  sc_dt::sc_fix word(integer_bits + frac_bits, integer_bits, sc_dt::SC_RND, sc_dt::SC_SAT);
  word = value;
  return word.to_double();
}

}  // namespace

SinCosRom::SinCosRom(const RomConfig& config)
    : m_ideal(config.values == RomValues::ideal),
      m_linear(config.values == RomValues::table && config.linear),
      m_word_frac_bits(config.word_frac_bits) {
  if (m_ideal) return;
  m_table.resize(static_cast<std::size_t>(config.entries));
  for (int i = 0; i < config.entries; ++i) {
    // Node i sits at i * 360 / entries degrees; compute the angle in degrees so that nodes on
    // multiples of 90 degrees hold exact values.
    const SinCos exact = sincos_degrees(360.0 * i / config.entries);
    m_table[static_cast<std::size_t>(i)] = {quantise_word(exact.sin, config.word_frac_bits),
                                            quantise_word(exact.cos, config.word_frac_bits)};
  }
}

std::uint32_t SinCosRom::lower_node(double degrees, double& fraction) const {
  const double n = static_cast<double>(m_table.size());
  double position = fmod_360(degrees) / 360.0 * n;  // (-n, n)
  if (position < 0) position += n;
  double node = std::floor(position);
  fraction = position - node;  // exact: both lie in the same binade range as position
  if (node >= n) node -= n;
  return static_cast<std::uint32_t>(node);
}

SinCos SinCosRom::read_computed(double degrees) const {
  if (m_ideal) return sincos_degrees(degrees);
  double f = 0.0;
  const std::uint32_t i0 = lower_node(degrees, f);
  const SinCos& a = m_table[i0];
  if (f == 0.0) return a;  // on a node: the word itself
  const SinCos& b = m_table[(i0 + 1) % m_table.size()];
  // The interpolator's output is a ROM-format word again.
  return {quantise_word(a.sin + f * (b.sin - a.sin), m_word_frac_bits),
          quantise_word(a.cos + f * (b.cos - a.cos), m_word_frac_bits)};
}

double SinCosRom::step_degrees() const {
  return m_ideal ? 0.0 : 360.0 / static_cast<double>(m_table.size());
}

}  // namespace raycross
