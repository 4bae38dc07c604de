// Running a sweep's points as `raycross run` processes, in parallel, resumably, one sweep per
// output directory at a time.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>

#include "cli/sweep.h"
#include "cli/sweep_definition.h"

namespace raycross::sweep_detail {

std::string shell_quote(const std::string& s);

// One sweep or merge per directory at a time; the kernel drops the lock when the process
// ends, however it ends.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int m_fd = -1;
};

// The raycross executable, absolute, to run points with.
std::string resolve_self(const std::string& self);

// Refuses a directory that holds another sweep (or another slice of this one).
void check_existing_manifest(const std::filesystem::path& out, const Sweep& s, int index,
                             int count);

// Runs this shard's unfinished points into o.out_dir; exit status as for sweep_command.
int run_sweep(const SweepOptions& o, const Sweep& s, std::ostream& out, std::ostream& err);

}  // namespace raycross::sweep_detail
