#pragma once
// `graspsim serve`: the user-guided session in a browser. A Session holds one scene (meshes
// prepared once), the user's choices (approach point and tilt, grip, hand side and size), at
// most one running plan and its ranked grasps; it answers the JSON API (README "serve") by
// calling the same app:: functions as the CLI. A Server puts a session and the page's files
// behind HTTP (cpp-httplib, private to server.cpp) on 127.0.0.1 unless told otherwise.
//
//   serve::ServeOptions options;
//   options.scene = "scenes/cylinder.yaml";
//   serve::Session session(options);                        // loads and prepares the scene
//   serve::Response r = session.Handle("GET", "/api/scene", "");   // r.status, r.body (JSON)
//   serve::Server server(session, options);
//   int port = server.Bind();                                 // then server.Run() until Stop()

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace graspsim::serve {

struct ServeOptions {
  std::string scene;                 ///< the scene file
  std::string host = "127.0.0.1";    ///< address to bind (loopback unless told otherwise)
  int port = 8080;                   ///< 0: any free port
  std::string assets_dir;            ///< the page's folder (web/); empty: DefaultAssetsDir()
  std::string out_dir;               ///< where Save writes; empty: app::OutputDir(scene)
  int threads = 0;                   ///< planner threads; 0: the scene's planner.threads
  std::size_t max_body_bytes = 64 * 1024;  ///< larger request bodies get 413
};

/// The page's folder of this build (planner/serve/web, with node_modules/three from
/// scripts/setup).
std::string DefaultAssetsDir();

/// An answer: HTTP status, content type and body.
struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

/// A bad request: its HTTP status (400, 404, 405, 409, 413, 422) and what is wrong.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// The API's endpoints (README "serve" lists them with their bodies).
enum class Endpoint {
  kScene, kMeshes, kColor, kGrips, kGripThumbnail, kSetApproach, kSetGrip, kSetHand, kStartHand,
  kStartPlan, kPlanStatus, kCancelPlan, kGrasps, kGrasp, kGraspHand, kGraspSkin, kGraspImage,
  kShake, kSave,
};

/// One API request, parsed and checked (every number finite and in range), before the session
/// acts on it. Lengths in m, angles in degrees as sent.
struct ApiCall {
  Endpoint endpoint = Endpoint::kScene;
  int index = -1;                    ///< grip index or grasp id from the path
  /// approach, grip, hand: the scene's second hand (body "hand": "second") instead of the first
  bool second_hand = false;
  std::string name;                  ///< colour method, grip name, hand side
  std::string size;                  ///< hand size: a percentile name ("" = keep)
  std::optional<double> hand_length_m, hand_breadth_m;
  Eigen::Vector3d point_P = Eigen::Vector3d::Zero();   ///< approach point, part frame (m)
  Eigen::Vector2d tilt_deg = Eigen::Vector2d::Zero();  ///< approach tilt [about x, about y]
  std::optional<double> time_s;      ///< plan time budget (s)
  std::optional<int> grasps;         ///< plan sample count
  std::optional<std::uint64_t> seed;
  std::optional<int> grasp;          ///< save: the grasp id drawn to grasp.png
};

/// Parses an API request (method, path without query, body). Throws ApiError: 404 for an unknown
/// path, 405 for a known path with another method, 400 for a malformed body or a value out of
/// range, naming the key and what was expected.
ApiCall ParseApiRequest(const std::string& method, const std::string& path,
                        const std::string& body);

/// ParseApiRequest as an answer, never throwing (a fuzzing entry point): 200 and the parsed call
/// as JSON, or the error's status and {"error": message}.
Response CheckApiRequest(const std::string& method, const std::string& path,
                         const std::string& body);

/// The file a GET of url_path (decoded, below the mount point, e.g. "app.js") serves from root:
/// the regular file root/url_path when its path has no ".." segment, no backslash or NUL, and it
/// still lies inside root once symbolic links are resolved; nullopt otherwise (traversal,
/// absolute paths, links out of root, missing files, folders).
std::optional<std::string> ServedFile(const std::string& root, const std::string& url_path);

/// A browser session on one scene.
class Session {
 public:
  /// Loads the scene and prepares its meshes (app::PrepareSceneMeshes); throws InputError for a
  /// bad scene, as `graspsim plan` does.
  explicit Session(const ServeOptions& options);
  ~Session();  ///< stops a running plan and waits for it
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Answers an API request; never throws: a bad request gets its ApiError status with
  /// {"error": message}, bad input to the library 422, anything else 500.
  Response Handle(const std::string& method, const std::string& path, const std::string& body);

  /// Cancels a running plan and waits for it to return (files already saved stay as they are:
  /// every write is a temporary file and a rename).
  void Stop();

  const std::string& scene_dir() const;   ///< the scene file's folder (served under /files/)
  const std::string& out_dir() const;     ///< where Save writes

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The HTTP front of a session: /api/... to Session::Handle, /files/... from the scene folder,
/// /vendor/three/... from the assets' node_modules/three, everything else from the assets'
/// page/ folder (index.html at /). Bodies over options.max_body_bytes get 413.
class Server {
 public:
  Server(Session& session, const ServeOptions& options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds options.host:options.port (port 0: any free one) and returns the port; throws
  /// InputError naming the address when it cannot be bound.
  int Bind();
  /// Answers requests until Stop (call Bind first).
  void Run();
  /// Stops Run from any thread; requests being answered are finished first.
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The whole `graspsim serve`: session, server, answering until `stop` reads true (polled every
/// 50 ms: a signal handler may set it), then stops the server and the session. on_ready gets the
/// page's address once bound. Throws InputError for a bad scene or address.
void Serve(const ServeOptions& options, const std::atomic<bool>& stop,
           const std::function<void(const std::string& url)>& on_ready);

}  // namespace graspsim::serve
