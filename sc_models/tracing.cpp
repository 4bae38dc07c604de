#include "tracing.h"

namespace raycross {

namespace {
std::string strip_vcd(const std::string& path) {
  const std::string ext = ".vcd";
  if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0)
    return path.substr(0, path.size() - ext.size());
  return path;
}
}  // namespace

Tracer::Tracer(sc_core::sc_module_name name, const std::string& path, sc_core::sc_time period,
               std::uint64_t start_cycle, std::uint64_t end_cycle)
    : sc_core::sc_module(name),
      m_path(strip_vcd(path) + ".vcd"),
      m_file(sc_core::sc_create_vcd_trace_file(strip_vcd(path).c_str())),
      m_period(period),
      m_start(start_cycle),
      m_end(end_cycle) {
  // The VCD's time unit is the kernel's resolution (1 ps); the library says so at info level
  // on every run, which would clutter the summary.
  sc_core::sc_report_handler::set_actions("default timescale unit used for tracing",
                                          sc_core::SC_DO_NOTHING);
  sc_core::sc_trace(m_file, m_clk, "top.clk");
  SC_HAS_PROCESS(Tracer);
  SC_THREAD(window_thread);
}

Tracer::~Tracer() { sc_core::sc_close_vcd_trace_file(m_file); }

void Tracer::window_thread() {
  if (m_start > 0) wait(m_period * static_cast<double>(m_start));
  m_active = true;
  for (auto& refresh : m_refresh) refresh();
  // A reference clock inside the window only. It stops as soon as the model has nothing left
  // to do, so it never keeps the simulation alive on its own.
  const sc_core::sc_time half = m_period / 2.0;
  for (std::uint64_t cycle = m_start; m_end == 0 || cycle <= m_end; ++cycle) {
    m_clk = true;
    wait(half);
    m_clk = false;
    wait(half);
    if (!sc_core::sc_pending_activity()) break;
  }
  m_active = false;
}

}  // namespace raycross
