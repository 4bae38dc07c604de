#include "cli/sweep_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <ostream>
#include <thread>
#include <vector>

#include "cli/run.h"
#include "cli/sweep_launch.h"
#include "cli/sweep_table.h"
#include "input/scene.h"
#include "util/atomic_file.h"
#include "util/input_error.h"
#include "util/json_text.h"
#include "util/key_override.h"

namespace raycross::sweep_detail {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

bool starts_with(const std::string& s, const char* prefix) {
  return s.compare(0, std::strlen(prefix), prefix) == 0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Text helpers

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_./=:,+-@%") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

namespace {

std::string duration_text(double seconds) {
  char buf[32];
  if (seconds < 0) seconds = 0;
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.0fs", std::ceil(seconds));
  } else if (seconds < 3600) {
    const long s = std::lround(seconds);
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60);
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", m / 60, m % 60);
  }
  return buf;
}

std::string seconds_text(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  return buf;
}

// The line of a point's log that says why it failed: the first error line after the command.
std::string failure_reason(const fs::path& log) {
  std::ifstream is(log);
  std::string line, last;
  bool first = true;
  while (std::getline(is, line)) {
    if (first) {  // the command line the log starts with
      first = false;
      if (starts_with(line, "$ ")) continue;
    }
    if (starts_with(line, "error") || starts_with(line, "internal error")) return line;
    if (!line.empty()) last = line;
  }
  return last;
}

std::string status_text(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

// ---------------------------------------------------------------------------------------------
// Running points

struct Child {
  pid_t pid = -1;
  std::size_t slot = 0;  // index into the shard's point list
  Clock::time_point start;
};

void noop_handler(int) {}

// Blocks SIGCHLD/SIGINT/SIGTERM for sigtimedwait while alive; restores everything after.
class SignalGuard {
 public:
  SignalGuard() {
    sigemptyset(&m_set);
    sigaddset(&m_set, SIGCHLD);
    sigaddset(&m_set, SIGINT);
    sigaddset(&m_set, SIGTERM);
    sigprocmask(SIG_BLOCK, &m_set, &m_old_mask);
    struct sigaction sa {};
    sa.sa_handler = noop_handler;
    sigemptyset(&sa.sa_mask);
    // A handler (not SIG_DFL) so that a blocked SIGCHLD is always queued for sigtimedwait.
    sigaction(SIGCHLD, &sa, &m_old[0]);
    sigaction(SIGINT, &sa, &m_old[1]);
    sigaction(SIGTERM, &sa, &m_old[2]);
  }
  ~SignalGuard() {
    sigaction(SIGCHLD, &m_old[0], nullptr);
    sigaction(SIGINT, &m_old[1], nullptr);
    sigaction(SIGTERM, &m_old[2], nullptr);
    sigprocmask(SIG_SETMASK, &m_old_mask, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // The signal that arrived within `seconds`, or 0.
  int wait(double seconds) const {
    timespec ts;
    ts.tv_sec = static_cast<time_t>(seconds);
    ts.tv_nsec = static_cast<long>((seconds - static_cast<double>(ts.tv_sec)) * 1e9);
    siginfo_t info;
    const int s = sigtimedwait(&m_set, &info, &ts);
    return s < 0 ? 0 : s;
  }
  const sigset_t& old_mask() const { return m_old_mask; }

 private:
  sigset_t m_set, m_old_mask;
  struct sigaction m_old[3];
};

struct Progress {
  std::ostream& err;
  bool bar;
  std::size_t total = 0, done = 0, failed = 0, to_run = 0, completed = 0;
  Clock::time_point start = Clock::now();
  std::size_t running = 0;

  double eta() const {
    if (completed == 0) return -1;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    return elapsed / static_cast<double>(completed) * static_cast<double>(to_run - completed);
  }
  std::string eta_text() const {
    const double e = eta();
    return e < 0 ? "?" : duration_text(e);
  }
  void draw() const {
    if (!bar) return;
    constexpr int kWidth = 30;
    const int filled = total ? static_cast<int>(kWidth * done / total) : kWidth;
    err << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
        << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << done << "/"
        << total << "  failed " << failed << "  running " << running << "  ETA " << eta_text()
        << "\033[K" << std::flush;
  }
  // A line that stays (a failure, or every point without a terminal).
  void line(const std::string& text) const {
    if (bar) err << "\r\033[K";
    err << text << "\n";
    draw();
    err << std::flush;
  }
  // The final state stays on screen above the summary.
  void end() const {
    if (!bar) return;
    draw();
    err << "\n" << std::flush;
  }
};

}  // namespace

DirectoryLock::DirectoryLock(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), 0, "cannot create the output directory: " + ec.message());
  const fs::path path = dir / ".sweep.lock";
  m_fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (m_fd < 0)
    throw InputError(path.string(), 0, std::string("cannot open: ") + std::strerror(errno));
  if (flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
    close(m_fd);
    throw InputError(dir.string(), 0, "another raycross sweep is running in this directory");
  }
}

DirectoryLock::~DirectoryLock() { close(m_fd); }

std::string resolve_self(const std::string& self) {
  std::error_code ec;
  const fs::path target = fs::read_symlink(self, ec);
  return ec ? fs::absolute(self).string() : target.string();
}

void check_existing_manifest(const fs::path& out, const Sweep& s, int index, int count) {
  const std::optional<json> m = read_manifest(out);
  if (!m) return;
  const std::string where = (out / "sweep.json").string();
  if ((*m)["definition_hash"] != s.definition_hash)
    throw InputError(where, 0,
                     "this directory holds a different sweep (of " +
                         m->value("sweep_file", std::string("?")) +
                         "); use another --out directory");
  if ((*m)["shard"]["index"] != index || (*m)["shard"]["count"] != count)
    throw InputError(where, 0,
                     "this directory holds shard " + shard_text(*m) + " of the sweep, not " +
                         std::to_string(index) + "/" + std::to_string(count));
}

int run_sweep(const SweepOptions& o, const Sweep& s, std::ostream& out, std::ostream& err) {
  const fs::path dir = fs::absolute(o.out_dir);
  check_existing_manifest(dir, s, o.shard_index, o.shard_count);
  const DirectoryLock lock(dir);
  check_existing_manifest(dir, s, o.shard_index, o.shard_count);  // as it is under the lock
  std::error_code ec;
  fs::create_directories(dir / "points", ec);
  if (!ec) fs::create_directories(dir / "shared", ec);  // reference results (reference_cache.h)
  if (ec) throw InputError(o.out_dir, 0, "cannot create the output directory: " + ec.message());
  write_atomically(dir / "sweep.json",
                   json_text(manifest_json(s, o.shard_index, o.shard_count), 2) + "\n");

  const std::string self = resolve_self(o.self_binary);
  const int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // This shard's points, in point order.
  std::vector<const Point*> mine;
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(o.shard_count)) == o.shard_index)
      mine.push_back(&s.points[i]);

  std::vector<std::optional<std::string>> rows(mine.size());
  std::vector<std::size_t> queue;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    rows[k] = finished_row(s, *mine[k], point_dir(dir, *mine[k]));
    if (!rows[k]) queue.push_back(k);
  }
  const fs::path csv = dir / "sweep.csv";
  write_csv(csv, s, rows);

  Progress progress{err, o.progress_bar};
  progress.total = mine.size();
  progress.done = mine.size() - queue.size();
  progress.to_run = queue.size();
  const std::size_t skipped = progress.done;
  if (skipped > 0 && !queue.empty())
    progress.line("raycross sweep: " + std::to_string(skipped) + " of " +
                  std::to_string(mine.size()) + " points already done, running " +
                  std::to_string(queue.size()));

  const int null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null_fd < 0) throw std::runtime_error("cannot open /dev/null");
  std::vector<Child> running;
  std::vector<std::pair<const Point*, std::string>> failures;
  std::size_t next = 0;
  int stop_signal = 0;
  Clock::time_point stop_time;
  // Points that share a scene run one after another on that scene, loaded once here and handed
  // to each point's process: a point that changes only the architecture neither regenerates
  // nor reloads it. Within a scene, points keep their order.
  std::vector<std::vector<std::string>> keys(mine.size());
  for (std::size_t k : queue) keys[k] = scene_key(s, *mine[k]);
  std::stable_sort(queue.begin(), queue.end(),
                   [&keys](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::optional<std::vector<std::string>> shared_key;
  std::optional<Scene> shared_scene;  // none when fewer than two points share it, or it failed
  const auto scene_for = [&](std::size_t slot) -> const Scene* {
    if (o.run_point == nullptr) return nullptr;
    if (shared_key != keys[slot]) {
      shared_key = keys[slot];
      shared_scene.reset();
      const std::size_t sharing = static_cast<std::size_t>(
          std::count_if(queue.begin() + static_cast<std::ptrdiff_t>(next) - 1, queue.end(),
                        [&](std::size_t k) { return keys[k] == keys[slot]; }));
      if (sharing > 1) {
        std::vector<KeyOverride> overrides;
        try {
          for (const std::string& kv : keys[slot])
            overrides.push_back(parse_override(kv, "--scene-set"));
          shared_scene = load_scene(s.scene_path, overrides);
        } catch (const InputError&) {
          // Each point then loads it itself and reports the error in its own log.
        }
      }
    }
    return shared_scene ? &*shared_scene : nullptr;
  };
  {
    const SignalGuard signals;
    const auto launch = [&](std::size_t slot) {
      const Point& p = *mine[slot];
      const Scene* scene = scene_for(slot);
      const fs::path pdir = point_dir(dir, p);
      std::error_code e;
      fs::remove_all(pdir, e);  // leftovers of a failed or killed attempt
      fs::create_directories(pdir, e);
      const std::vector<std::string> args = point_args(s, p, self, pdir);
      const fs::path log = pdir / "log.txt";
      const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      pid_t pid = -1;
      if (log_fd >= 0) {
        std::string header = "$";
        for (const std::string& a : args) header += " " + shell_quote(a);
        header += "\n";
        if (scene != nullptr)
          header += "# on the scene the sweep loaded once for the points sharing it\n";
        ssize_t ignored = write(log_fd, header.data(), header.size());
        (void)ignored;
        pid = scene != nullptr ? fork_run(o.run_point, point_options(s, p, pdir, scene), log_fd,
                                          null_fd, signals.old_mask())
                               : spawn(args, log_fd, null_fd, signals.old_mask());
        close(log_fd);
      }
      if (pid < 0) {
        ++progress.completed;
        ++progress.done;
        ++progress.failed;
        const std::string why = std::string("cannot start: ") + std::strerror(errno);
        failures.emplace_back(&p, why);
        progress.line("[" + std::to_string(progress.done) + "/" + std::to_string(progress.total) +
                      "] " + p.label + ": FAILED (" + why + ")");
        return;
      }
      running.push_back({pid, slot, Clock::now()});
    };

    while (true) {
      while (stop_signal == 0 && static_cast<int>(running.size()) < jobs && next < queue.size())
        launch(queue[next++]);
      progress.running = running.size();
      if (running.empty()) break;
      progress.draw();

      const int sig = signals.wait(0.5);
      if (sig == SIGINT || sig == SIGTERM) {
        // A second signal, or children slow to stop, escalate to SIGKILL.
        const int kill_with = stop_signal == 0 ? SIGTERM : SIGKILL;
        if (stop_signal == 0) {
          stop_signal = sig;
          stop_time = Clock::now();
          progress.line(std::string("raycross sweep: ") + strsignal(sig) +
                        ", stopping the running points");
        }
        for (const Child& c : running) kill(c.pid, kill_with);
      } else if (stop_signal != 0 && Clock::now() - stop_time > std::chrono::seconds(5)) {
        for (const Child& c : running) kill(c.pid, SIGKILL);
      }

      bool changed = false;
      for (auto it = running.begin(); it != running.end();) {
        int status = 0;
        const pid_t r = waitpid(it->pid, &status, WNOHANG);
        if (r == 0 || (r < 0 && errno == EINTR)) {
          ++it;
          continue;
        }
        const Child c = *it;
        it = running.erase(it);
        progress.running = running.size();
        changed = true;
        const Point& p = *mine[c.slot];
        const fs::path pdir = point_dir(dir, p);
        const double took = std::chrono::duration<double>(Clock::now() - c.start).count();
        const bool ok = r > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
        // Finished means stats.json, whatever the status: the same rule as resuming, so a
        // point stopped right after it published is kept.
        rows[c.slot] = finished_row(s, p, pdir);
        if (!rows[c.slot] && stop_signal != 0) continue;  // stopped by us: neither done nor failed
        ++progress.completed;
        ++progress.done;
        const std::string head = "[" + std::to_string(progress.done) + "/" +
                                 std::to_string(progress.total) + "] " + p.label + ": ";
        if (rows[c.slot]) {
          if (!progress.bar)
            progress.line(head + "done in " + seconds_text(took) + " (ETA " + progress.eta_text() +
                          ")");
        } else {
          ++progress.failed;
          std::string why = ok ? "finished without stats.json" : status_text(status);
          const std::string reason = failure_reason(pdir / "log.txt");
          if (!reason.empty()) why += ": " + reason;
          failures.emplace_back(&p, why);
          progress.line(head + "FAILED (" + why + "), log " + (pdir / "log.txt").string());
        }
      }
      if (changed) write_csv(csv, s, rows);
    }
  }
  close(null_fd);
  progress.end();
  write_csv(csv, s, rows);

  std::size_t finished = 0;
  for (const auto& row : rows) finished += row ? 1 : 0;
  const double wall = std::chrono::duration<double>(Clock::now() - progress.start).count();
  out << "raycross sweep: " << s.file_abs << ", " << s.points.size() << " points";
  if (o.shard_count > 1)
    out << " (shard " << o.shard_index << "/" << o.shard_count << ": " << mine.size() << ")";
  out << "\n  run " << progress.completed << ", skipped " << skipped << " (already done), failed "
      << failures.size();
  if (stop_signal != 0)
    out << ", not finished " << (queue.size() - progress.completed) << " ("
        << strsignal(stop_signal) << ")";
  out << "\n";
  for (const auto& [p, why] : failures)
    out << "  failed: " << p->label << ": " << why << " (log "
        << (point_dir(dir, *p) / "log.txt").string() << ")\n";
  out << "  wall " << (wall < 60 ? seconds_text(wall) : duration_text(wall)) << "\n";
  out << "  wrote " << csv.string() << " (" << finished << " of " << mine.size() << " points)\n";
  if (stop_signal != 0) return 128 + stop_signal;
  return failures.empty() ? 0 : 3;
}

}  // namespace raycross::sweep_detail
