// Opt-in VCD tracing, set up once at the top. SystemC's sc_fifo::trace() records nothing in a
// release build of the library, so blocks mirror what is worth seeing (busy flags, object and
// group indices, FIFO fill levels, the comparator's best hit) into Traced<T> members that are
// registered here. Only a configured cycle window is recorded: outside it the mirrored values
// hold still, so the VCD of a long run with many lanes stays small enough for GTKWave.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <systemc>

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
  T m_shown{};  // what the VCD sees
  Tracer* m_tracer = nullptr;
};

class Tracer : public sc_core::sc_module {
 public:
  // `path` is the VCD file name including ".vcd". end_cycle 0: record to the end.
  Tracer(sc_core::sc_module_name name, const std::string& path, sc_core::sc_time period,
         std::uint64_t start_cycle, std::uint64_t end_cycle);
  ~Tracer() override;

  bool active() const { return m_active; }

  template <class T>
  void add(Traced<T>& value, const std::string& signal_name) {
    value.m_tracer = this;
    sc_core::sc_trace(m_file, value.m_shown, signal_name);
    m_refresh.push_back([&value] { value.m_shown = value.m_live; });
  }

  const std::string& path() const { return m_path; }

 private:
  void window_thread();

  std::string m_path;
  sc_core::sc_trace_file* m_file;
  sc_core::sc_time m_period;
  std::uint64_t m_start, m_end;
  bool m_active = false;
  bool m_clk = false;
  std::vector<std::function<void()>> m_refresh;
};

template <class T>
void Traced<T>::set(const T& value) {
  m_live = value;
  if (m_tracer && m_tracer->active()) m_shown = value;
}

}  // namespace raycross
