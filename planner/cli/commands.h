#pragma once
// Each graspsim subcommand lives in its own file in planner/cli/ and registers itself on the app.

#include <Eigen/Core>
#include <atomic>
#include <string>
#include <utility>

namespace CLI {
class App;
}

namespace graspsim::cli {

/// Exit codes shared by all subcommands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUnusable = 1;  ///< the input was read but is not usable (e.g. check)
inline constexpr int kExitBadInput = 2;  ///< bad input or usage: a message says what and where
inline constexpr int kExitInterrupted = 130;  ///< stopped by SIGINT/SIGTERM after writing its work

/// Thrown by a subcommand's callback to end the program with this exit code after it has
/// printed its own output (main catches it).
struct Exit {
  int code;
};

/// Installs SIGINT and SIGTERM handlers that set the returned flag (each resets itself, so a
/// second signal ends the program the usual way). The long commands check the flag, write what
/// is done and exit with kExitInterrupted.
const std::atomic<bool>& CatchInterrupts();

/// "x,y,z" -> the point; throws InputError naming `option` unless it is three finite numbers.
Eigen::Vector3d ParsePoint(const std::string& text, const std::string& option);

/// "WxH" -> (W, H); throws InputError naming `option` unless each is in [16, 8192] pixels.
std::pair<int, int> ParseSize(const std::string& text, const std::string& option);

/// graspsim check SCENE|MESH [--json] [--units U]: mesh report of a scene's meshes or one mesh.
void AddCheckCommand(CLI::App& app);
/// `graspsim hands` and `graspsim grips` (planner/cli/hands_command.cpp).
void AddHandsCommand(CLI::App& app);
/// graspsim render SCENE: draws the scene to a PNG (planner/cli/render_command.cpp).
void AddRenderCommand(CLI::App& app);
/// graspsim plan SCENE: the grasp planner (planner/cli/plan_command.cpp).
void AddPlanCommand(CLI::App& app);


/// graspsim color: feasibility colouring (planner/cli/color_command.cpp).
void AddColorCommand(CLI::App& app);

/// graspsim quality CONTACTS.json: epsilon, volume and force closure of one grasp (planner/quality.h).
void AddQualityCommand(CLI::App& app);

/// graspsim batch STUDY -o DIR: a study of many plans (planner/cli/batch_command.cpp).
void AddBatchCommand(CLI::App& app);

/// graspsim serve SCENE: the browser session (planner/cli/serve_command.cpp).
void AddServeCommand(CLI::App& app);

/// graspsim shake GRASPS.json: dynamic shake test of the best grasps (planner/cli/shake_command.cpp).
void AddShakeCommand(CLI::App& app);

}  // namespace graspsim::cli
