// raycross: command-line entry point (SPEC §3).
#include <cstdlib>
#include <iostream>

#include <CLI/CLI.hpp>
#include <systemc>

#include "run.h"

// The library's banner would precede every summary and every error. It is printed before
// sc_main runs, so a static initializer turns it off.
static const bool kNoBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1) == 0;

int sc_main(int argc, char* argv[]) {
  (void)kNoBanner;
  // Model failures surface as exceptions with a clean message, never as an abort.
  sc_core::sc_report_handler::set_actions(sc_core::SC_ERROR, sc_core::SC_THROW);
  sc_core::sc_report_handler::set_actions(sc_core::SC_FATAL, sc_core::SC_THROW);

  CLI::App app{"raycross: a transaction-level model of a ray-tracing accelerator"};
  app.require_subcommand(1);

  raycross::RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "simulate a scene on an architecture");
  run_cmd->add_option("--config", run.config_path, "architecture YAML")->required();
  run_cmd->add_option("--scene", run.scene_path, "scene YAML")->required();
  run_cmd->add_option("--out", run.out_dir, "output directory")->required();
  run_cmd->add_option("--set", run.overrides, "override a config key: key=value (repeatable)");
  run_cmd->add_option("--vcd", run.vcd_path, "write a VCD trace to FILE");
  run_cmd->add_flag("--strict", run.strict, "exit non-zero when a ray differs from the reference");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n" << "run 'raycross --help' for usage\n";
    return 2;
  }
  if (*run_cmd) return raycross::run_command(run, std::cout, std::cerr);
  return 2;
}
