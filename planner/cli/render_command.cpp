// graspsim render SCENE: a snapshot of the scene (app::RenderScene) drawn offscreen to a PNG.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "planner/app/app.h"
#include "planner/cli/commands.h"
#include "sim/error.h"

namespace graspsim::cli {
namespace {

struct RenderOptions {
  std::string scene;
  std::string output;
  std::string view;
  std::string size;
  int supersample = 0;
  int threads = 0;
  std::string hand_look;
};

void RunRender(const RenderOptions& options) {
  planner::SceneSpec scene = planner::LoadScene(options.scene);
  if (options.threads > 0) scene.planner.threads = options.threads;
  if (!options.hand_look.empty()) scene.render.hand_skin = options.hand_look == "skin";
  int width = 0, height = 0;
  if (!options.size.empty()) std::tie(width, height) = ParseSize(options.size, "--size");
  namespace fs = std::filesystem;
  fs::path out = options.output;
  if (out.empty()) out = fs::path(app::OutputDir(scene)) / "scene.png";
  app::SceneImage picture;
  app::WithThreads(scene.planner.threads, [&] {
    const app::SceneMeshes meshes = app::PrepareSceneMeshes(scene);
    picture = app::RenderScene(scene, meshes, options.view, width, height, options.supersample);
  });
  for (const std::string& note : picture.notes) std::cerr << "graspsim render: note: " << note << "\n";
  if (out.has_parent_path()) {
    std::error_code error;
    fs::create_directories(out.parent_path(), error);
    if (error) {
      throw InputError(out.string() + ": cannot create the output folder (was: " +
                       error.message() + ")");
    }
  }
  sim::WritePng(picture.image, out.string());
  std::cout << "graspsim render: wrote " << out.string() << " (" << picture.image.width() << " x "
            << picture.image.height() << ", " << picture.view
            << (picture.arrow ? ", approach arrow" : "") << (picture.hand ? ", open hand" : "")
            << ")\n";
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw the scene (part, see-through obstacles, approach arrow, open hand) to a PNG");
  cmd->add_option("SCENE", options->scene, "scene file (YAML)")->required();
  cmd->add_option("-o,--output", options->output,
                  "PNG file to write (default: <output dir>/scene.png)");
  cmd->add_option("--view", options->view,
                  "approach, iso, front, side or top (default: the scene's render.camera or view)")
      ->check(CLI::IsMember({"approach", "iso", "front", "side", "top"}));
  cmd->add_option("--size", options->size, "image size WIDTHxHEIGHT (default: render.size)");
  cmd->add_option("--supersample", options->supersample,
                  "samples per pixel along each axis, 1 to 4 (default: render.supersample)")
      ->check(CLI::Range(1, 4));
  cmd->add_option("--threads", options->threads, "worker threads (default: the scene's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hand", options->hand_look,
                  "draw the hand as its skin or its collision links (default: render.hand)")
      ->check(CLI::IsMember({"skin", "links"}));
  cmd->callback([options] { RunRender(*options); });
}

}  // namespace graspsim::cli
