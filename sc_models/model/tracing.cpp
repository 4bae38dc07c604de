#include "model/tracing.h"

#include <algorithm>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "util/input_error.h"

namespace raycross {

namespace fs = std::filesystem;

namespace {

// VCD identifier codes: base 94 over the printable characters '!' .. '~'.
std::string vcd_id(std::size_t n) {
  std::string id;
  do {
    id += static_cast<char>('!' + n % 94);
    n /= 94;
  } while (n > 0);
  return id;
}

void append_binary(std::string& out, std::uint64_t bits, int width) {
  out += 'b';
  int top = width - 1;
  // Leading zeros may be left out (a VCD vector is zero-extended); a negative value may not.
  while (top > 0 && ((bits >> top) & 1u) == 0) --top;
  for (int b = top; b >= 0; --b) out += ((bits >> b) & 1u) ? '1' : '0';
  out += ' ';
}

constexpr std::size_t kFlushBytes = 1 << 20;

}  // namespace

void append_vcd_value(std::string& out, bool v) { out += v ? '1' : '0'; }
void append_vcd_value(std::string& out, int v) {
  append_binary(out, static_cast<std::uint32_t>(v), 32);
}
void append_vcd_value(std::string& out, std::uint32_t v) { append_binary(out, v, 32); }
void append_vcd_value(std::string& out, std::int64_t v) {
  append_binary(out, static_cast<std::uint64_t>(v), 64);
}
void append_vcd_value(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "r%.17g ", v);
  out += buf;
}

Tracer::Tracer(const std::string& path, std::uint64_t period_ps, sc_core::sc_time cycle_length,
               std::uint64_t start_cycle, std::uint64_t end_cycle, const std::string& clock_name)
    : m_path(path),
      m_output(path),
      m_period(period_ps),
      m_cycle_ticks(cycle_length.value()),
      m_start(start_cycle),
      m_end(end_cycle),
      m_last_window_cycle(end_cycle ? end_cycle : UINT64_MAX),
      m_clock_id(vcd_id(0)) {
  // Everything that would stop the trace from being written is found now, before the run.
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw InputError(path, 0, "is a folder: the trace needs a file name (e.g. trace.vcd)");
  if (fs::exists(target, ec) && !fs::is_regular_file(target, ec))
    throw InputError(path, 0, "is not a regular file: the trace would replace it");
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::exists(folder, ec))
    throw InputError(path, 0,
                     "cannot write the trace: folder " + folder.string() + " does not exist");
  if (!fs::is_directory(folder, ec))
    throw InputError(path, 0, "cannot write the trace: " + folder.string() + " is not a folder");
  m_file = std::fopen(m_output.temporary().c_str(), "wb");
  if (!m_file)
    throw InputError(
        path, 0,
        "cannot write the trace (" + m_output.temporary().string() + "): " + std::strerror(errno));

  const std::size_t dot = clock_name.rfind('.');
  m_clock_scope = dot == std::string::npos ? "" : clock_name.substr(0, dot);
  m_clock_leaf = dot == std::string::npos ? clock_name : clock_name.substr(dot + 1);
  m_names.insert(clock_name);
}

// Closed before m_output removes the unpublished file.
Tracer::~Tracer() {
  if (m_file) std::fclose(m_file);
}

void Tracer::declare(const std::string& name, const char* type, int width,
                     std::function<void(std::string&)> value) {
  if (m_header_written) throw std::logic_error("trace signal " + name + " added after the start");
  if (!m_names.insert(name).second) throw std::logic_error("trace signal " + name + " added twice");
  const std::size_t dot = name.rfind('.');
  Signal s;
  s.scope = dot == std::string::npos ? "" : name.substr(0, dot);
  s.leaf = dot == std::string::npos ? name : name.substr(dot + 1);
  s.type = type;
  s.width = width;
  s.id = vcd_id(m_signals.size() + 1);  // 0 is the clock
  s.value = std::move(value);
  m_signals.push_back(std::move(s));
  m_dirty_flag.push_back(0);
}

void Tracer::write_header() {
  if (m_header_written) return;
  m_header_written = true;
  m_buffer += "$version raycross " RAYCROSS_VERSION " $end\n";
  m_buffer += "$comment one cycle is " + std::to_string(m_period) +
              " ps (clock_period_ns); window: cycles " + std::to_string(m_start) + " to " +
              (m_end ? std::to_string(m_end) : "the end") + " $end\n";
  m_buffer += "$timescale 1 ps $end\n";

  // The scope tree of the dotted names, each scope's variables then its sub-scopes, in the
  // order of registration (the elaboration order: lanes by index).
  struct Node {
    std::string name;
    std::vector<std::size_t> children;
    std::vector<std::string> vars;
  };
  std::vector<Node> nodes(1);
  std::map<std::string, std::size_t> by_path{{"", 0}};
  const auto node_of = [&](const std::string& scope) {
    std::size_t at = 0;
    std::string path;
    std::size_t begin = 0;
    while (begin < scope.size()) {
      const std::size_t dot = scope.find('.', begin);
      const std::size_t end = dot == std::string::npos ? scope.size() : dot;
      const std::string part = scope.substr(begin, end - begin);
      path += (path.empty() ? "" : ".") + part;
      auto found = by_path.find(path);
      if (found == by_path.end()) {
        found = by_path.emplace(path, nodes.size()).first;
        nodes.push_back({part, {}, {}});
        nodes[at].children.push_back(found->second);
      }
      at = found->second;
      begin = end + 1;
    }
    return at;
  };
  const auto var = [](const std::string& type, int width, const std::string& id,
                      const std::string& leaf) {
    std::string range;
    if (width > 1 && type != "real") range = " [" + std::to_string(width - 1) + ":0]";
    return "$var " + type + " " + std::to_string(width) + " " + id + " " + leaf + range + " $end\n";
  };
  nodes[node_of(m_clock_scope)].vars.push_back(var("wire", 1, m_clock_id, m_clock_leaf));
  for (const Signal& s : m_signals)
    nodes[node_of(s.scope)].vars.push_back(var(s.type, s.width, s.id, s.leaf));

  const std::function<void(std::size_t)> emit = [&](std::size_t n) {
    const Node& node = nodes[n];
    if (n != 0) m_buffer += "$scope module " + node.name + " $end\n";
    for (const std::string& v : node.vars) m_buffer += v;
    for (std::size_t c : node.children) emit(c);
    if (n != 0) m_buffer += "$upscope $end\n";
  };
  emit(0);
  m_buffer += "$enddefinitions $end\n";
}

void Tracer::stamp(std::uint64_t ps) {
  if (m_stamped && ps == m_last_stamp) return;
  m_buffer += '#';
  m_buffer += std::to_string(ps);
  m_buffer += '\n';
  m_last_stamp = ps;
  m_stamped = true;
}

void Tracer::dump(bool clock_high) {
  write_header();
  stamp(m_start * m_period);
  m_buffer += "$dumpvars\n";
  m_buffer += (clock_high ? "1" : "0") + m_clock_id + "\n";
  for (Signal& s : m_signals) {
    s.shown.clear();
    s.value(s.shown);
    m_buffer += s.shown + s.id + "\n";
  }
  m_buffer += "$end\n";
  m_dumped = true;
  m_next_clock = m_start + 1;
}

void Tracer::write_changes() {
  // In declaration order, so the file does not depend on the order the kernel ran the blocks.
  std::sort(m_dirty.begin(), m_dirty.end());
  std::string v;
  for (std::size_t i : m_dirty) {
    Signal& s = m_signals[i];
    v.clear();
    s.value(v);
    if (v == s.shown) continue;
    s.shown = v;
    m_buffer += v + s.id + "\n";
  }
}

void Tracer::clear_dirty() {
  for (std::size_t i : m_dirty) m_dirty_flag[i] = 0;
  m_dirty.clear();
  if (m_buffer.size() >= kFlushBytes) flush_buffer();
}

void Tracer::clock_cycles(std::uint64_t from, std::uint64_t to) {
  if (to > m_last_window_cycle) to = m_last_window_cycle + 1;
  for (std::uint64_t c = from; c < to; ++c) {
    stamp(c * m_period);
    m_buffer += "1" + m_clock_id + "\n";
    stamp(c * m_period + m_period / 2);
    m_buffer += "0" + m_clock_id + "\n";
    if (m_buffer.size() >= kFlushBytes) flush_buffer();
  }
  if (to > m_next_clock) m_next_clock = to;
}

void Tracer::advance(std::uint64_t cycle) {
  // The values now are those of the end of cycle m_open; they hold until `cycle`.
  const std::uint64_t x = m_open;
  m_open = cycle;
  if (m_finished) return clear_dirty();
  if (!m_dumped) {
    // The window opens inside [x, cycle): its first cycle shows these values. It is a cycle of
    // the run (a change comes later), so the clock ticks in it.
    if (cycle > m_start) {
      dump(true);
      stamp(m_start * m_period + m_period / 2);
      m_buffer += "0" + m_clock_id + "\n";
    }
    return clear_dirty();
  }
  if (x <= m_last_window_cycle) {
    clock_cycles(m_next_clock, x);
    stamp(x * m_period);
    m_buffer += "1" + m_clock_id + "\n";
    write_changes();
    stamp(x * m_period + m_period / 2);
    m_buffer += "0" + m_clock_id + "\n";
    m_next_clock = x + 1;
  }
  clear_dirty();
}

void Tracer::finish(std::uint64_t run_end) {
  if (m_finished) return;
  const std::uint64_t x = m_open;
  if (!m_dumped) {
    // No change since the window opened (or before it): the values now are its first cycle's.
    if (m_start <= run_end) {
      dump(m_start < run_end);
      if (m_start < run_end) {
        stamp(m_start * m_period + m_period / 2);
        m_buffer += "0" + m_clock_id + "\n";
      }
    }
  } else if (x <= m_last_window_cycle && x <= run_end) {
    // The changes of the last cycle with any; at the run's end itself the clock stays low.
    clock_cycles(m_next_clock, x);
    stamp(x * m_period);
    if (x < run_end) m_buffer += "1" + m_clock_id + "\n";
    write_changes();
    if (x < run_end) {
      stamp(x * m_period + m_period / 2);
      m_buffer += "0" + m_clock_id + "\n";
    }
    m_next_clock = x + 1;
  }
  for (std::size_t i : m_dirty) m_dirty_flag[i] = 0;
  m_dirty.clear();
  write_header();
  if (m_dumped) {
    // The VCD ends with the window, or with the run if that ends first.
    const std::uint64_t stop = m_last_window_cycle < run_end ? m_last_window_cycle + 1 : run_end;
    clock_cycles(m_next_clock, stop);
    stamp(stop * m_period);
  } else {
    m_buffer += "$comment the window starts at cycle " + std::to_string(m_start) +
                ", after the run ended at cycle " + std::to_string(run_end) +
                ": nothing recorded $end\n";
  }
  m_finished = true;
  flush_buffer();
  const bool closed = std::fclose(m_file) == 0;
  m_file = nullptr;
  if (m_write_failed || !closed)
    throw std::runtime_error("cannot write the trace " + m_output.temporary().string() + ": " +
                             std::strerror(errno));
}

void Tracer::flush_buffer() {
  if (m_buffer.empty() || !m_file) return;
  if (std::fwrite(m_buffer.data(), 1, m_buffer.size(), m_file) != m_buffer.size())
    m_write_failed = true;
  m_buffer.clear();
}

void Tracer::publish() {
  if (!m_finished) throw std::logic_error("the trace is published before the run finished");
  m_output.publish();
}

}  // namespace raycross
