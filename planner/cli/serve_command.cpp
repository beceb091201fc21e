// graspsim serve SCENE: the user-guided session in a browser (serve::Serve) until Ctrl-C.

#include <CLI/CLI.hpp>
#include <iostream>

#include "planner/cli/commands.h"
#include "planner/serve/serve.h"

namespace graspsim::cli {

void AddServeCommand(CLI::App& app) {
  auto o = std::make_shared<serve::ServeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Plan interactively in a browser: a local web page and JSON API on the scene");
  cmd->add_option("SCENE", o->scene, "scene file (YAML)")->required();
  cmd->add_option("--port", o->port, "port to listen on (0: any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", o->host,
                  "address to bind (127.0.0.1: this machine only; 0.0.0.0 opens it to the network)")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->out_dir, "folder Save writes to (default: the scene's output.dir or out/<scene name>)");
  cmd->add_option("--threads", o->threads, "planner threads (default: the scene's planner.threads)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--assets", o->assets_dir, "the page's folder (default: this build's planner/serve/web)");
  cmd->callback([o] {
    const std::atomic<bool>& stop = CatchInterrupts();
    serve::Serve(*o, stop, [](const std::string& url) {
      std::cout << "graspsim serve: open " << url << " (Ctrl-C stops)" << std::endl;
    });
    std::cout << "graspsim serve: stopped" << std::endl;
  });
}

}  // namespace graspsim::cli
