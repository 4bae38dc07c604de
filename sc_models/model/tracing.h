// Opt-in VCD tracing, set up once at the top. SystemC's sc_fifo::trace() records nothing in a
// release build of the library, so blocks mirror what is worth seeing (busy flags, object and
// group indices, FIFO fill levels, the comparator's best hit) into Traced<T> members that are
// registered here.
//
// The tracer writes the VCD itself rather than through sc_trace: the kernel counts cycles on a
// fixed period of its own (top.h), and the VCD's time axis is cycles x clock_period_ns, so the
// period can never change what the model does. Values are sampled once per cycle (the last
// value a cycle sets is the one shown), in 1 ps steps.
//
// Only the window from `start_cycle` to `end_cycle` (0: to the end of the run) is recorded, so
// the VCD of a long run with many lanes stays small enough for GTKWave; it starts with every
// value at the window's first cycle and ends at the window's end, or at the run's end if that
// comes first. The file is written under `path`.partial and renamed to `path` by publish(), so a
// failed or killed run never leaves a file under the final name.
//
// Signals are named by their SystemC path (top.cross.lane_0.mtr2.busy): the VCD's scopes are
// the blocks, so each signal sits in the scope of the block it belongs to. Signed values
// (indices, where -1 means none) are VCD `integer`s: two's complement, shown as -1 by viewers.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <unordered_set>
#include <vector>

#include <systemc>

#include "model/systemc.h"

#include "util/atomic_file.h"

namespace raycross {

class Tracer;

template <class T>
class Traced {
 public:
  void set(const T& value);
  const T& value() const { return m_live; }

 private:
  friend class Tracer;
  T m_live{};
  Tracer* m_tracer = nullptr;
  std::size_t m_index = 0;
};

// How a C++ type is declared in the VCD and how its value is written.
template <class T>
struct VcdType;
template <>
struct VcdType<bool> {
  static constexpr const char* type = "wire";
  static constexpr int width = 1;
};
template <>
struct VcdType<int> {  // FIFO fill levels: never negative
  static constexpr const char* type = "wire";
  static constexpr int width = 32;
};
template <>
struct VcdType<std::uint32_t> {
  static constexpr const char* type = "wire";
  static constexpr int width = 32;
};
template <>
struct VcdType<std::int64_t> {  // indices, -1 for none: signed
  static constexpr const char* type = "integer";
  static constexpr int width = 64;
};
template <>
struct VcdType<double> {
  static constexpr const char* type = "real";
  static constexpr int width = 64;
};

// The value part of a VCD value change ("1", "b101 ", "r2.5 "), appended to `out`.
void append_vcd_value(std::string& out, bool v);
void append_vcd_value(std::string& out, int v);
void append_vcd_value(std::string& out, std::uint32_t v);
void append_vcd_value(std::string& out, std::int64_t v);
void append_vcd_value(std::string& out, double v);

class Tracer {
 public:
  // Opens `path`.partial for writing; throws InputError naming `path` when the trace cannot be
  // written there (a folder, a missing folder, no permission). `period_ps` is one cycle on the
  // VCD's time axis (even, >= 2); `cycle_length` one cycle of kernel time; end_cycle 0: record
  // to the end. The clock, `clock_name`, toggles inside the window only.
  Tracer(const std::string& path, std::uint64_t period_ps, sc_core::sc_time cycle_length,
         std::uint64_t start_cycle, std::uint64_t end_cycle, const std::string& clock_name);
  ~Tracer();  // removes the temporary file unless published
  Tracer(const Tracer&) = delete;
  Tracer& operator=(const Tracer&) = delete;

  // Registers a value under its full dotted name; every name must be unique. Elaboration only.
  template <class T>
  void add(Traced<T>& value, const std::string& name) {
    value.m_tracer = this;
    value.m_index = m_signals.size();
    declare(name, VcdType<T>::type, VcdType<T>::width,
            [&value](std::string& out) { append_vcd_value(out, value.m_live); });
  }

  // Called before a traced value changes, at the current kernel time.
  void changing(std::size_t index) {
    const std::uint64_t cycle = kernel_ticks() / m_cycle_ticks;
    if (cycle != m_open) advance(cycle);
    if (!m_dirty_flag[index]) {
      m_dirty_flag[index] = 1;
      m_dirty.push_back(index);
    }
  }

  // The run's last ray was resolved at cycle `run_end`: writes the rest of the window and
  // closes the temporary file (throws std::runtime_error on a write error).
  void finish(std::uint64_t run_end);
  // Renames the finished trace to its final name.
  void publish();

  const std::string& path() const { return m_path; }
  std::uint64_t period_ps() const { return m_period; }
  std::uint64_t start_cycle() const { return m_start; }
  std::uint64_t end_cycle() const { return m_end; }  // 0: the run's end
  // After finish(): the VCD's last time stamp (ps), and whether the window held any of the run.
  std::uint64_t last_timestamp_ps() const { return m_last_stamp; }
  bool recorded() const { return m_dumped; }

 private:
  struct Signal {
    std::string scope, leaf;  // "top.cross.lane_0.mtr2", "busy"
    std::string type;
    int width;
    std::string id;
    std::function<void(std::string&)> value;
    std::string shown;  // what the VCD holds now
  };
  void declare(const std::string& name, const char* type, int width,
               std::function<void(std::string&)> value);
  void advance(std::uint64_t cycle);
  void close_cycle(std::uint64_t cycle, bool last);
  void dump(bool clock_high);
  void write_changes();
  void clock_cycles(std::uint64_t from, std::uint64_t to);  // edges of cycles [from, to)
  void stamp(std::uint64_t ps);
  void write_header();
  void flush_buffer();
  void clear_dirty();

  std::string m_path;
  PendingFile m_output;  // m_path's temporary name, removed unless published
  std::FILE* m_file = nullptr;
  std::string m_buffer;
  bool m_write_failed = false;
  std::uint64_t m_period;
  std::uint64_t m_cycle_ticks;  // kernel ticks per cycle
  std::uint64_t m_start, m_end;
  std::uint64_t m_last_window_cycle;  // end_cycle, or the largest cycle when 0
  std::string m_clock_scope, m_clock_leaf, m_clock_id;
  std::vector<Signal> m_signals;
  std::unordered_set<std::string> m_names;
  std::vector<char> m_dirty_flag;
  std::vector<std::size_t> m_dirty;  // signals changed in cycle m_open
  std::uint64_t m_open = 0;          // the cycle whose changes are being collected
  std::uint64_t m_next_clock = 0;    // first cycle whose clock edges are not written yet
  std::uint64_t m_last_stamp = 0;
  bool m_stamped = false;
  bool m_header_written = false;
  bool m_dumped = false;
  bool m_finished = false;
};

template <class T>
void Traced<T>::set(const T& value) {
  if (m_tracer && !(value == m_live)) m_tracer->changing(m_index);
  m_live = value;
}

}  // namespace raycross
