// Test-bench parts shared by the block tests: scenes built in code, a pacing source and sink
// for any transaction type (random gaps and back-pressure from a fixed seed), and time helpers.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <systemc>

#include "input/config.h"
#include "input/scene.h"
#include "model/model_context.h"
#include "model/systemc.h"

namespace raycross::tb {

// Axis-aligned box [-hx, hx] x [-hy, hy] x [-hz, hz]; face order +x, -x, +y, -y, +z, -z.
inline Prototype box_prototype(const std::string& name, double hx, double hy, double hz) {
  Prototype p;
  p.name = name;
  for (int i = 0; i < 8; ++i)
    p.vertices.push_back({(i & 1) ? hx : -hx, (i & 2) ? hy : -hy, (i & 4) ? hz : -hz});
  const glm::dvec3 normals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  const double half[6] = {hx, hx, hy, hy, hz, hz};
  for (int f = 0; f < 6; ++f) {
    Face face;
    face.normal = normals[f];
    face.p0 = normals[f] * half[f];
    face.d = plane_offset(face.normal, face.p0);
    p.faces.push_back(face);
  }
  return p;
}

// A prototype with `faces` planes: the box's six, then extra copies of +x pushed outwards
// (never binding), so CR timing can be tested for any face count with known results.
inline Prototype padded_box(std::size_t faces) {
  Prototype p = box_prototype("box" + std::to_string(faces), 1, 1, 1);
  while (p.faces.size() < faces) {
    Face extra = p.faces[0];
    extra.p0 = {2.0 + static_cast<double>(p.faces.size()), 0, 0};
    extra.d = plane_offset(extra.normal, extra.p0);
    p.faces.push_back(extra);
  }
  p.faces.resize(faces);
  return p;
}

// `count` unit cubes along +z at z = 10, 20, ..., and one ray from the origin along +z.
// A random convex polyhedron: the box with its corners cut by random planes (convex by
// construction; the cores need no closed loop, only planes).
inline Prototype random_polyhedron(std::mt19937_64& rng) {
  Prototype p = box_prototype("cut", 1, 1.5, 0.75);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 6; ++k) {
    glm::dvec3 n{g(rng), g(rng), g(rng)};
    n /= std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    Face f;
    f.normal = n;
    f.p0 = n * 1.1;
    f.d = plane_offset(f.normal, f.p0);
    p.faces.push_back(f);
  }
  return p;
}

inline Scene cube_row_scene(std::size_t count, std::size_t faces = 6, std::size_t rays = 1) {
  Scene s;
  s.file = "bench";
  s.prototypes.push_back(padded_box(faces));
  for (std::size_t i = 0; i < count; ++i) {
    Object o;
    o.position = {0, 0, 10.0 * static_cast<double>(i + 1)};
    s.objects.push_back(o);
  }
  for (std::size_t r = 0; r < rays; ++r)
    s.rays.push_back({{0.01 * static_cast<double>(r), 0, 0}, {0, 0, 1}});
  return s;
}

// Pacing: a deterministic random gap of 0..max_gap cycles before each transfer.
class Pacer {
 public:
  Pacer(unsigned seed, unsigned max_gap) : m_rng(seed), m_max_gap(max_gap) {}
  unsigned next() {
    return m_max_gap ? std::uniform_int_distribution<unsigned>(0, m_max_gap)(m_rng) : 0;
  }

 private:
  std::mt19937 m_rng;
  unsigned m_max_gap;
};

template <class T>
class Source : public sc_core::sc_module {
 public:
  sc_core::sc_fifo_out<T> out;
  std::vector<std::uint64_t> sent_at;

  Source(sc_core::sc_module_name name, const ModelContext& ctx, std::vector<T> items,
         Pacer pacer = Pacer(0, 0))
      : sc_core::sc_module(name),
        out("out"),
        m_ctx(ctx),
        m_items(std::move(items)),
        m_pacer(pacer) {
    RAYCROSS_THREAD(Source, thread);
  }

 private:
  void thread() {
    for (const T& item : m_items) {
      const unsigned gap = m_pacer.next();
      if (gap) wait(m_ctx.until(gap));
      out.write(item);
      sent_at.push_back(m_ctx.now());
    }
  }
  const ModelContext& m_ctx;
  std::vector<T> m_items;
  Pacer m_pacer;
};

template <class T>
class Sink : public sc_core::sc_module {
 public:
  sc_core::sc_fifo_in<T> in;
  std::vector<T> items;
  std::vector<std::uint64_t> received_at;

  Sink(sc_core::sc_module_name name, const ModelContext& ctx, Pacer pacer = Pacer(0, 0))
      : sc_core::sc_module(name), in("in"), m_ctx(ctx), m_pacer(pacer) {
    RAYCROSS_THREAD(Sink, thread);
  }

 private:
  void thread() {
    for (;;) {
      const unsigned gap = m_pacer.next();
      if (gap) wait(m_ctx.until(gap));
      items.push_back(in.read());
      received_at.push_back(m_ctx.now());
    }
  }
  const ModelContext& m_ctx;
  Pacer m_pacer;
};

// A config with distinct unit latencies so that a wrong formula cannot pass by accident.
inline Config timing_config() {
  Config c;
  c.file = "bench";
  c.kpr = 1;
  c.latency.mul = 3;
  c.latency.add = 2;
  c.latency.div = 7;
  c.latency.cmp = 1;
  c.rom.latency = 2;
  c.rom.ports = 3;
  c.cross.d1_latency = 5;
  c.fifo_depth = 2;
  c.prune = false;  // the full architecture: the closed forms are its timing
  return c;
}

inline sc_core::sc_time period() { return sc_core::sc_time(1, sc_core::SC_NS); }

}  // namespace raycross::tb
