// graspsim: the command-line program. Subcommands are registered from planner/cli/*.cpp.

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "planner/cli/commands.h"
#include "sim/error.h"
#include "sim/mesh_io.h"

int main(int argc, char** argv) {
  CLI::App app{"graspsim: user-guided grasp planning for digital human and robot hands"};
  app.set_version_flag("--version", "graspsim 0.1.0");
  app.require_subcommand(1);
  // what one mesh may cost while loading (sim::DefaultMemoryLimitBytes reads the variable)
  app.add_option_function<std::string>(
         "--memory-limit",
         [](const std::string& size) {
           graspsim::sim::ParseByteSize(size);  // a bad size is an error here, not later
           ::setenv("GRASPSIM_MEMORY_LIMIT", size.c_str(), 1);
         },
         "memory one mesh may take to load, e.g. 512M or 2G (default: half of the available "
         "memory; also the environment variable GRASPSIM_MEMORY_LIMIT)")
      ->trigger_on_parse();
  graspsim::cli::AddCheckCommand(app);
  graspsim::cli::AddQualityCommand(app);
  graspsim::cli::AddHandsCommand(app);
  graspsim::cli::AddRenderCommand(app);
  graspsim::cli::AddColorCommand(app);
  graspsim::cli::AddPlanCommand(app);
  graspsim::cli::AddShakeCommand(app);
  graspsim::cli::AddBatchCommand(app);
  graspsim::cli::AddServeCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const graspsim::cli::Exit& e) {
    return e.code;
  } catch (const graspsim::InputError& e) {
    std::cerr << "graspsim: error: " << e.what() << "\n";
    return graspsim::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "graspsim: error: " << e.what() << "\n";
    return graspsim::cli::kExitBadInput;
  }
  return graspsim::cli::kExitOk;
}
