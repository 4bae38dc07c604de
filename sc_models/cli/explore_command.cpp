#include "cli/explore_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/explore_space.h"
#include "cli/sweep_definition.h"
#include "util/atomic_file.h"
#include "util/input_error.h"
#include "util/json_text.h"

namespace raycross {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Runs argv[0] with `args` and waits: its exit status, 128 + the signal that ended it.
int run_and_wait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int explore_command(const ExploreOptions& o, std::ostream& out, std::ostream& err) {
  const fs::path dir(o.out_dir);
  const fs::path space_json = dir / "space.json";
  try {
    ExploreSpace space = load_explore_space(o.space_file);
    if (o.trials > 0) space.trials = o.trials;
    const json j = explore_space_json(space);
    std::error_code ec;
    if (fs::exists(space_json, ec)) {
      const std::optional<json> old = sweep_detail::read_json(space_json);
      if (!old || !old->contains("definition_hash"))
        throw InputError(space_json.string(), 0, "cannot read this search's record");
      if ((*old)["definition_hash"] != j["definition_hash"])
        throw InputError(o.out_dir, 0,
                         "holds another search (" + (*old).value("space_file", std::string("?")) +
                             "); give a new --out to start this one");
    }
    if (o.python.empty() || access(o.python.c_str(), X_OK) != 0)
      throw InputError(o.space_file, 0,
                       "the search runs in Python with Optuna, and there is no interpreter at " +
                           (o.python.empty() ? std::string("(none)") : o.python) +
                           ": run tools/setup-python.sh (it makes .venv), or set "
                           "RAYCROSS_PYTHON");
    if (!fs::is_regular_file(o.driver, ec))
      throw InputError(o.driver, 0, "the search driver is missing");
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw InputError(o.out_dir, 0, "cannot create the output directory");
    write_atomically(space_json, json_text(j, 2) + "\n");
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  }
  out.flush();
  const int status =
      run_and_wait({o.python, o.driver, space_json.string(), "--raycross", o.self_binary});
  if (status < 0) {
    err << "error: " << o.python << ": cannot run (" << std::strerror(errno) << ")\n";
    return 2;
  }
  if (status == 127) {
    err << "error: " << o.python << ": cannot run the search driver " << o.driver << "\n";
    return 2;
  }
  return status;
}

}  // namespace raycross
