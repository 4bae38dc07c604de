#include "cli/sweep_launch.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <exception>
#include <iostream>

namespace raycross::sweep_detail {

namespace fs = std::filesystem;

namespace {

// Calls `flag(name, "key=value")` for each of the point's settings as `raycross run` takes
// them: fixed keys first, so a point's own value of the same key comes later and wins.
template <class Flag>
void each_flag(const Sweep& s, const Point& p, Flag&& flag) {
  const std::size_t scope = std::strlen(kSceneScope);
  for (const std::vector<Setting>* list : {&s.fixed, &p.settings})
    for (const Setting& st : *list) {
      if (st.key.compare(0, scope, kSceneScope) == 0)
        flag("--scene-set", st.key.substr(scope) + "=" + st.value);
      else
        flag("--set", st.key + "=" + st.value);
    }
}

// fork() with the child's stdin from /dev/null, stdout and stderr into `log_fd`, and SIGTERM
// when the sweep dies, even by SIGKILL, so no orphan keeps writing into a point directory.
// Async-signal-safe calls only in the child, so that spawn() may exec after it.
pid_t fork_point(int log_fd, int null_fd) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (dup2(null_fd, STDIN_FILENO) < 0 || dup2(log_fd, STDOUT_FILENO) < 0 ||
      dup2(log_fd, STDERR_FILENO) < 0)
    _exit(127);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);
  return 0;
}

}  // namespace

std::vector<std::string> point_args(const Sweep& s, const Point& p, const std::string& self,
                                    const fs::path& out) {
  std::vector<std::string> args = {self,      "run",        "--config", s.config_path,
                                   "--scene", s.scene_path, "--out",    out.string()};
  each_flag(s, p, [&args](const char* name, std::string value) {
    args.push_back(name);
    args.push_back(std::move(value));
  });
  return args;
}

RunOptions point_options(const Sweep& s, const Point& p, const fs::path& out, const Scene* scene) {
  RunOptions o;
  o.config_path = s.config_path;
  o.scene_path = s.scene_path;
  o.out_dir = out.string();
  each_flag(s, p, [&o](const char* name, std::string value) {
    (std::strcmp(name, "--scene-set") == 0 ? o.scene_overrides : o.overrides)
        .push_back(std::move(value));
  });
  o.loaded_scene = scene;
  o.reference_cache_dir = (out.parent_path().parent_path() / "shared").string();
  return o;
}

std::vector<std::string> scene_key(const Sweep& s, const Point& p) {
  return point_options(s, p, {}, nullptr).scene_overrides;
}

pid_t spawn(const std::vector<std::string>& args, int log_fd, int null_fd,
            const sigset_t& child_mask) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork_point(log_fd, null_fd);
  if (pid != 0) return pid;
  sigprocmask(SIG_SETMASK, &child_mask, nullptr);
  execv(argv[0], argv.data());
  const char msg[] = "error: cannot execute the raycross binary\n";
  ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
  _exit(127);
}

pid_t fork_run(int (*run_point)(const RunOptions&, std::ostream&, std::ostream&),
               const RunOptions& options, int log_fd, int null_fd, const sigset_t& child_mask) {
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork_point(log_fd, null_fd);
  if (pid != 0) return pid;
  // exec would have reset the sweep's handlers; without it they are reset here.
  for (int sig : {SIGCHLD, SIGINT, SIGTERM}) std::signal(sig, SIG_DFL);
  sigprocmask(SIG_SETMASK, &child_mask, nullptr);
  int status = 3;
  try {
    status = run_point(options, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  }
  std::cout.flush();
  std::cerr.flush();
  _exit(status);
}

}  // namespace raycross::sweep_detail
