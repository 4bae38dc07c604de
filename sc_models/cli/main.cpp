// raycross: the command line (docs/format.md): run, sweep, scene, import, stability, diff,
// explore, keys.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <systemc>

#include "architecture/stats_catalogue.h"
#include "cli/diff_command.h"
#include "cli/explore_command.h"
#include "cli/import_command.h"
#include "cli/run.h"
#include "cli/scene_command.h"
#include "cli/stability.h"
#include "cli/sweep.h"
#include "input/config_schema.h"
#include "util/input_error.h"

// The library's banner would precede every summary and every error. It is printed before
// sc_main runs, so a static initializer turns it off.
static const bool kNoBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1) == 0;

namespace {

// "I/N" with 0 <= I < N.
bool parse_shard(const std::string& text, int& index, int& count) {
  static const std::regex form("([0-9]{1,9})/([0-9]{1,9})");  // stoi cannot overflow
  std::smatch m;
  if (!std::regex_match(text, m, form)) return false;
  index = std::stoi(m[1]);
  count = std::stoi(m[2]);
  return count >= 1 && index < count;
}

// The shipped data (the stiff-case catalogue) is found beside the executable's source tree,
// never through the working directory: RAYCROSS_DATA_DIR when set, else the repository the
// executable sits in (build/raycross is one level below it), else the source tree it was built
// from (RAYCROSS_SOURCE_DIR, set by CMakeLists.txt).
std::string data_path(const std::string& relative) {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("RAYCROSS_DATA_DIR"); dir != nullptr && *dir != '\0')
    return (fs::path(dir) / relative).string();
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path().parent_path() / relative;
    if (fs::exists(beside, ec)) return beside.string();
  }
  return (fs::path(RAYCROSS_SOURCE_DIR) / relative).string();
}

const char* const kExitCodes =
    "Exit status: 0 done; 2 invalid input (error: FILE:LINE: reason, and no output file is\n"
    "written or left half-written); 3 an internal failure";

}  // namespace

int sc_main(int argc, char* argv[]) {
  (void)kNoBanner;
  // Model failures surface as exceptions with a clean message, never as an abort.
  sc_core::sc_report_handler::set_actions(sc_core::SC_ERROR, sc_core::SC_THROW);
  sc_core::sc_report_handler::set_actions(sc_core::SC_FATAL, sc_core::SC_THROW);

  CLI::App app{"raycross: a transaction-level model of a ray-tracing accelerator"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("raycross ") + RAYCROSS_VERSION);
  app.footer(
      "Formats of every input and output: docs/format.md. Each command's --help names "
      "its outputs.");

  raycross::RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "simulate a scene on an architecture");
  run_cmd->add_option("--config", run.config_path, "architecture YAML")->required();
  run_cmd->add_option("--scene", run.scene_path, "scene YAML")->required();
  run_cmd->add_option("--out", run.out_dir, "output directory")->required();
  run_cmd->add_option("--set", run.overrides, "override a config key: key=value (repeatable)");
  run_cmd->add_option("--scene-set", run.scene_overrides,
                      "override a scene key: key=value, e.g. objects.generate.count=1000");
  run_cmd->add_option("--vcd", run.vcd_path, "write a VCD trace to FILE");
  run_cmd->add_option("--memory-trace", run.memory_trace_path,
                      "write every memory request to FILE in DRAMSys's trace format "
                      "(memory.kind dram)");
  run_cmd->add_flag("--strict", run.strict, "exit 3 when a ray differs from the reference model");
  run_cmd->add_flag("--strict-exact", run.strict_exact,
                    "exit 3 also when a compared ray's hit, object or face differs from the "
                    "exact reference (see error.rays)");
  run_cmd->footer(
      std::string(
          "Writes into --out: results.csv (ray,hit,object,face,t,hits), stats.json (cycles, block\n"
          "statistics, elaboration, resources, error report), and trace.vcd when tracing is on;\n"
          "each file appears complete or not at all. Prints a summary.\n") +
      kExitCodes + ", or a mismatch under --strict / --strict-exact.");
  run_cmd->add_flag("--no-prune", run.no_prune,
                    "build the full architecture, not only what the scene uses");

  raycross::SweepOptions sweep;
  std::string shard;
  CLI::App* sweep_cmd = app.add_subcommand("sweep", "run a grid of configurations and scenes");
  sweep_cmd->add_option("sweep", sweep.sweep_file, "sweep YAML (see docs/sweeps.md)");
  sweep_cmd->add_option("--out", sweep.out_dir, "output directory")->required();
  sweep_cmd->add_option("--jobs", sweep.jobs, "parallel points (default: the core count)")
      ->check(CLI::Range(1, 1024));
  sweep_cmd->add_option("--shard", shard, "run slice I of N (0-based): I/N");
  sweep_cmd->add_option("--merge", sweep.merge_dirs, "join the shard directories into --out");
  sweep_cmd->add_option("--emit-slurm", sweep.emit_slurm,
                        "write a Slurm job-array script running the shards, run nothing");
  sweep_cmd
      ->add_option("--slices", sweep.slices,
                   "array tasks of --emit-slurm without --shard 0/N (default 4)")
      ->check(CLI::Range(1, 100000));

  sweep_cmd->footer(
      std::string(
          "Writes into --out: sweep.csv (one row per point: its keys, cycles, resources, error),\n"
          "points/<id>/ with each point's results.csv and stats.json, and with --emit-slurm a job\n"
          "script. A rerun resumes: finished points are kept. See docs/sweeps.md.\n") +
      kExitCodes + ", or a point that failed.");

  raycross::SceneCommandOptions scene;
  CLI::App* scene_cmd =
      app.add_subcommand("scene", "write a scene's objects (e.g. a generated scene) as a table");
  scene_cmd->add_option("--scene", scene.scene_path, "scene YAML")->required();
  scene_cmd->add_option("--scene-set", scene.scene_overrides, "override a scene key: key=value");
  scene_cmd
      ->add_option("--out", scene.out_path,
                   "object table (CSV); a scene YAML using it is written beside it")
      ->required();

  scene_cmd->footer(
      std::string(
          "Writes the object table --out (prototype,x,y,z,psi,theta,gamma) and beside it a scene\n"
          "YAML of the same name that reads it; numbers in their shortest exact form.\n") +
      kExitCodes + ".");

  raycross::ImportCommandOptions import;
  CLI::App* import_cmd = app.add_subcommand(
      "import", "a mesh model (OBJ, PLY, STL, OFF, glTF/GLB) as a scene of convex prototypes");
  import_cmd->add_option("model", import.model_path, "the model file")->required();
  import_cmd->add_option("--out", import.out_path, "the scene YAML to write")->required();
  import_cmd->add_option("--camera", import.camera, "add a camera of W,H pixels framing the model");
  import_cmd
      ->add_option("--decompose", import.decompose,
                   "hull: each part's convex hull (default); acd: an approximate convex "
                   "decomposition by CoACD (Python)")
      ->check(CLI::IsMember({"hull", "acd"}));
  import_cmd->add_option("--report", import.report_path,
                         "also write a JSON report (parts, prototypes, faces, skipped parts)");
  import_cmd->footer(
      std::string(
          "Writes --out, a scene YAML with its objects inline, whole or not at all; prints a\n"
          "summary, and each skipped part and warning on stderr. See docs/import.md.\n") +
      kExitCodes + ".");

  raycross::StabilityOptions stability;
  stability.catalogue = data_path("scenes/stiff/cases.yaml");
  CLI::App* stability_cmd =
      app.add_subcommand("stability", "run the stiff and extreme cases in every datapath format");
  stability_cmd->add_option("--catalogue", stability.catalogue,
                            "the cases (default: the shipped scenes/stiff/cases.yaml)");
  stability_cmd->add_option("--out", stability.out_csv, "also write the table as CSV");
  stability_cmd->add_option(
      "--config", stability.config,
      "also run the cases in this config's datapath (its stages and divider)");
  stability_cmd->add_option("--set", stability.overrides,
                            "override a key of --config: key=value (repeatable)");

  stability_cmd->footer(
      std::string(
          "Prints one row per case and format (pass, fail (allowed) or FAIL, worst error over its\n"
          "bound); --out also writes it as CSV.\n") +
      kExitCodes + ", or a failure the catalogue does not allow.");

  raycross::DiffOptions diff;
  CLI::App* diff_cmd =
      app.add_subcommand("diff", "compare two runs' --out directories ray by ray and stat by stat");
  diff_cmd->add_option("run_a", diff.run_a, "the first run's --out directory")->required();
  diff_cmd->add_option("run_b", diff.run_b, "the second run's --out directory")->required();
  diff_cmd->add_option("--out", diff.out_csv,
                       "write every difference as CSV (scope,key,field,a,b)");
  diff_cmd->add_option("--show", diff.show, "differing rays and stats printed (default 10)")
      ->check(CLI::Range(0, 1000000));
  diff_cmd->footer(
      "Prints the counts of differing rays (hit flips, objects, faces, t) and stats.json numbers\n"
      "(times excepted) and the first of each; --out writes them all. See docs/diff.md.\n"
      "Exit status: 0 the results are identical; 1 they differ; 2 invalid input (error:\n"
      "FILE:LINE: reason).");

  raycross::ExploreOptions explore;
  CLI::App* explore_cmd = app.add_subcommand(
      "explore", "search a design space for its Pareto set (Optuna), checked on the threads");
  explore_cmd->add_option("space", explore.space_file, "space YAML (see docs/explore.md)")
      ->required();
  explore_cmd->add_option("--out", explore.out_dir, "output directory (the study resumes there)")
      ->required();
  explore_cmd->add_option("--trials", explore.trials, "the search's trials, instead of the file's")
      ->check(CLI::Range(1, 100000));
  explore_cmd->footer(
      "Writes into --out: study.db (the Optuna study, which a rerun resumes), trials.csv,\n"
      "pareto.csv and pareto.png, best/<objective>.yaml (configs ready to run), spot_check.csv\n"
      "and trials/<n>/ (each trial's run). Needs tools/setup-python.sh's .venv (or\n"
      "RAYCROSS_PYTHON).\n"
      "Exit status: 0 done; 2 invalid input (error: FILE:LINE: reason); 3 a spot-checked point's\n"
      "cycles differ on the SystemC threads, or the search failed.");

  CLI::App* keys_cmd = app.add_subcommand(
      "keys", "print every configuration key: its type and range, default, unit and meaning");
  bool stats_keys = false;
  keys_cmd->add_flag("--stats", stats_keys,
                     "print every stats.json key instead, with its unit and meaning");
  keys_cmd->footer(
      "Prints a Markdown table: docs/configuration.md holds the configuration's, docs/format.md\n"
      "the statistics'.\n" +
      std::string(kExitCodes) + ".");

  // CLI11 would call an unknown word "not expected" or ask for a subcommand: name the commands.
  if (argc > 1 && argv[1][0] != '-') {
    const std::vector<CLI::App*> commands = app.get_subcommands([](CLI::App*) { return true; });
    std::string names;
    bool known = false;
    for (std::size_t i = 0; i < commands.size(); ++i) {
      known = known || commands[i]->get_name() == argv[1];
      names += (i == 0 ? "" : i + 1 == commands.size() ? " and " : ", ") + commands[i]->get_name();
    }
    if (!known) {
      std::cerr << "error: unknown command '" << argv[1] << "' (the commands are " << names << ")\n"
                << "run 'raycross --help' for usage\n";
      return 2;
    }
  }

  try {
    app.parse(argc, argv);
    if (*sweep_cmd && !shard.empty() && !parse_shard(shard, sweep.shard_index, sweep.shard_count))
      throw CLI::ValidationError("--shard", "expected I/N with 0 <= I < N, got " + shard);
    if (*sweep_cmd && sweep.sweep_file.empty() && sweep.merge_dirs.empty())
      throw CLI::ValidationError("sweep", "give a sweep file, or --merge DIR...");
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n"
              << "run 'raycross --help' for usage\n";
    return 2;
  }
  // Each command answers bad input itself (exit 2); anything else escaping one is a defect of
  // raycross, reported as such rather than by the SystemC library's handler (exit 1).
  try {
    if (*run_cmd) return raycross::run_command(run, std::cout, std::cerr);
    if (*sweep_cmd) {
      sweep.self_binary = "/proc/self/exe";
      sweep.progress_bar = isatty(STDERR_FILENO) != 0;
      sweep.run_point = raycross::run_command;
      return raycross::sweep_command(sweep, std::cout, std::cerr);
    }
    if (*scene_cmd) return raycross::scene_command(scene, std::cout, std::cerr);
    if (*import_cmd) {
      // CoACD's interpreter: RAYCROSS_PYTHON, else the repository's .venv, else python3.
      if (const char* python = std::getenv("RAYCROSS_PYTHON"); python != nullptr && *python)
        import.python = python;
      else if (const std::string venv = data_path(".venv/bin/python");
               std::filesystem::exists(venv))
        import.python = venv;
      return raycross::import_command(import, std::cout, std::cerr);
    }
    if (*explore_cmd) {
      if (const char* python = std::getenv("RAYCROSS_PYTHON"); python != nullptr && *python)
        explore.python = python;
      else
        explore.python = data_path(".venv/bin/python");
      explore.driver = data_path("tools/explore.py");
      std::error_code ec;
      explore.self_binary = std::filesystem::canonical("/proc/self/exe", ec).string();
      return raycross::explore_command(explore, std::cout, std::cerr);
    }
    if (*diff_cmd) return raycross::diff_command(diff, std::cout, std::cerr);
    if (*stability_cmd) return raycross::stability_command(stability, std::cout, std::cerr);
    if (*keys_cmd) {
      std::cout << (stats_keys ? raycross::stats_reference_markdown()
                               : raycross::config_reference_markdown());
      return 0;
    }
  } catch (const raycross::InputError& e) {
    std::cerr << e.message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}
