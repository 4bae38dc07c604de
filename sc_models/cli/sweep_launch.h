// Starting a sweep's points: the `raycross run` command line of a point, and the processes that
// run it, either by exec or, for points that share a scene the sweep loaded, by fork alone.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/run.h"
#include "cli/sweep_definition.h"

namespace raycross::sweep_detail {

// The point's `raycross run` command line, `self` the executable.
std::vector<std::string> point_args(const Sweep& s, const Point& p, const std::string& self,
                                    const std::filesystem::path& out);

// The point's own run, as `raycross run` with point_args() would do it, on a scene already
// loaded (null: the run loads it); its scene-scope settings must be the ones it was loaded with.
RunOptions point_options(const Sweep& s, const Point& p, const std::filesystem::path& out,
                         const Scene* scene);

// The scene overrides of a point, in order: points with equal keys run on the same scene.
std::vector<std::string> scene_key(const Sweep& s, const Point& p);

// Starts `args` with stdout and stderr appended to `log_fd`; the child gets SIGTERM when the
// sweep dies.
pid_t spawn(const std::vector<std::string>& args, int log_fd, int null_fd,
            const sigset_t& child_mask);

// Runs `options` in a child process, as spawn() runs `raycross run`, but without exec: the child
// starts with the parent's loaded scene (copy-on-write, so neither time nor memory is spent on a
// second copy). The caller must be single-threaded, so that the child may run any code.
pid_t fork_run(int (*run_point)(const RunOptions&, std::ostream&, std::ostream&),
               const RunOptions& options, int log_fd, int null_fd, const sigset_t& child_mask);

}  // namespace raycross::sweep_detail
