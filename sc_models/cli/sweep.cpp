#include "cli/sweep.h"

#include <cctype>
#include <filesystem>
#include <optional>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/sweep_definition.h"
#include "cli/sweep_runner.h"
#include "cli/sweep_table.h"
#include "util/atomic_file.h"
#include "util/input_error.h"
#include "util/json_text.h"

namespace raycross {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace sweep_detail;

namespace {

// ---------------------------------------------------------------------------------------------
// Merging shard directories

int merge_sweep(const SweepOptions& o, const std::optional<Sweep>& from_file, std::ostream& out,
                std::ostream& err) {
  const fs::path dir = fs::absolute(o.out_dir);
  std::optional<Sweep> sweep = from_file;
  std::optional<json> reference;  // the manifest the others must agree with
  std::vector<fs::path> sources;
  for (const std::string& d : o.merge_dirs) {
    const fs::path src = fs::absolute(d);
    std::error_code ec;
    if (fs::exists(dir, ec) && fs::equivalent(src, dir, ec))
      throw InputError(d, 0, "the merge output must be a directory other than the shards");
    const std::optional<json> m = read_manifest(src);
    if (!m) throw InputError(d, 0, "not a sweep directory (no sweep.json)");
    if (!sweep) {
      try {
        sweep = sweep_from_manifest(*m);
      } catch (const json::exception& e) {
        throw InputError((src / "sweep.json").string(), 0, std::string("unreadable: ") + e.what());
      }
    }
    if ((*m)["definition_hash"] != sweep->definition_hash)
      throw InputError((src / "sweep.json").string(), 0,
                       from_file ? "holds a different sweep than " + from_file->file_abs
                                 : "holds a different sweep than " + o.merge_dirs.front());
    if (!reference) reference = m;
    sources.push_back(src);
  }
  const Sweep& s = *sweep;
  check_existing_manifest(dir, s, 0, 1);
  const DirectoryLock lock(dir);
  check_existing_manifest(dir, s, 0, 1);
  std::error_code ec;
  fs::create_directories(dir / "points", ec);
  if (ec) throw InputError(o.out_dir, 0, "cannot create the output directory: " + ec.message());
  write_atomically(dir / "sweep.json", json_text(manifest_json(s, 0, 1), 2) + "\n");

  std::vector<std::optional<std::string>> rows(s.points.size());
  std::size_t copied = 0, present = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Point& p = s.points[i];
    const fs::path target = point_dir(dir, p);
    rows[i] = finished_row(s, p, target);
    if (rows[i]) {
      ++present;
      continue;
    }
    for (const fs::path& src : sources) {
      const fs::path from = point_dir(src, p);
      if (!finished_row(s, p, from)) continue;
      // Copy beside the target, then rename: the point appears whole or not at all.
      const fs::path tmp = dir / "points" / ("." + p.id + ".merging");
      fs::remove_all(tmp);
      fs::copy(from, tmp, fs::copy_options::recursive);
      fs::remove_all(target);
      fs::rename(tmp, target);
      rows[i] = finished_row(s, p, target);
      ++copied;
      break;
    }
  }
  const fs::path csv = dir / "sweep.csv";
  write_csv(csv, s, rows);

  std::size_t finished = 0;
  for (const auto& row : rows) finished += row ? 1 : 0;
  out << "raycross sweep --merge: " << sources.size() << " directories, " << s.points.size()
      << " points\n  copied " << copied << ", already present " << present << ", missing "
      << (s.points.size() - finished) << "\n  wrote " << csv.string() << " (" << finished << " of "
      << s.points.size() << " points)\n";
  if (finished == s.points.size()) return 0;
  err << "error: " << (s.points.size() - finished)
      << " points are not finished in any merged directory (a failed point or a missing shard);"
         " run the sweep with --out "
      << o.out_dir << " to finish them\n";
  return 3;
}

// ---------------------------------------------------------------------------------------------
// Slurm

int emit_slurm(const SweepOptions& o, const Sweep& s, std::ostream& out) {
  if (o.shard_count > 1 && o.shard_index != 0)
    throw InputError("--shard", 0, "with --emit-slurm give --shard 0/N (N: the array size)");
  const int n = o.shard_count > 1 ? o.shard_count : o.slices;
  if (n < 1) throw InputError("--slices", 0, "must be at least 1");
  const std::string self = resolve_self(o.self_binary);
  const fs::path dir = fs::absolute(o.out_dir).lexically_normal();
  std::error_code ec;
  // Slurm does not create the directory of --output itself.
  fs::create_directories(dir, ec);
  if (ec) throw InputError(o.out_dir, 0, "cannot create the output directory: " + ec.message());

  const std::string cmd = shell_quote(self) + " sweep " + shell_quote(s.file_abs);
  std::string merge = cmd + " --out " + shell_quote(dir.string()) + " --merge";
  for (int i = 0; i < n; ++i)
    merge += " " + shell_quote((dir / ("shard_" + std::to_string(i))).string());
  std::string stem = fs::path(s.file_abs).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';

  std::ostringstream sh;
  sh << "#!/bin/bash\n"
     << "# raycross sweep " << s.file_abs << " as a Slurm job array: " << s.points.size()
     << " points in " << n << " shards, one per array task.\n"
     << "# Submit:  sbatch " << shell_quote(fs::absolute(o.emit_slurm).string()) << "\n"
     << "# When every task has finished, merge the shards into " << (dir / "sweep.csv").string()
     << ":\n"
     << "#   " << merge << "\n"
     << "#SBATCH --job-name=raycross-" << stem << "\n"
     << "#SBATCH --array=0-" << (n - 1) << "\n"
     << "#SBATCH --output=" << (dir / "slurm-%A_%a.out").string() << "\n";
  if (o.jobs > 0) sh << "#SBATCH --cpus-per-task=" << o.jobs << "\n";
  sh << "set -euo pipefail\n"
     << "exec " << cmd << " --out " << shell_quote(dir.string())
     << "/shard_${SLURM_ARRAY_TASK_ID} --shard ${SLURM_ARRAY_TASK_ID}/" << n
     << " --jobs ${SLURM_CPUS_PER_TASK:-1}\n";
  write_atomically(o.emit_slurm, sh.str());
  fs::permissions(o.emit_slurm,
                  fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  out << "raycross sweep: wrote " << o.emit_slurm << " (" << n << " array tasks, "
      << s.points.size() << " points)\n  submit: sbatch " << o.emit_slurm
      << "\n  then merge: " << merge << "\n";
  if (static_cast<std::size_t>(n) > s.points.size())
    out << "  note: " << n << " shards for " << s.points.size()
        << " points: the last shards have nothing to run\n";
  return 0;
}

}  // namespace

void check_sweep_text(const std::string& text, const std::string& file) {
  load_sweep_text(text, file);
}

int sweep_command(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  try {
    std::optional<Sweep> sweep;
    if (!o.sweep_file.empty()) sweep = load_sweep(o.sweep_file);
    if (!o.emit_slurm.empty()) {
      if (!sweep) throw InputError("--emit-slurm", 0, "needs the sweep file");
      return emit_slurm(o, *sweep, out);
    }
    if (!o.merge_dirs.empty()) return merge_sweep(o, sweep, out, err);
    if (!sweep) throw InputError("sweep", 0, "give a sweep file, or --merge DIR...");
    return run_sweep(o, *sweep, out, err);
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace raycross
