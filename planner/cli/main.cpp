// graspsim: the command-line program. Subcommands are registered from planner/cli/*.cpp.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "planner/cli/commands.h"
#include "sim/error.h"

int main(int argc, char** argv) {
  CLI::App app{"graspsim: user-guided grasp planning for digital human and robot hands"};
  app.set_version_flag("--version", "graspsim 0.1.0");
  app.require_subcommand(1);
  graspsim::cli::AddCheckCommand(app);
  graspsim::cli::AddQualityCommand(app);
  graspsim::cli::AddHandsCommand(app);
  graspsim::cli::AddRenderCommand(app);
  graspsim::cli::AddColorCommand(app);
  graspsim::cli::AddPlanCommand(app);
  graspsim::cli::AddShakeCommand(app);
  graspsim::cli::AddBatchCommand(app);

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
