// The HTTP front (cpp-httplib): routes to the session, the scene folder and the page's files;
// body size limit; a stop flag polled for signals.

// serve.h (Eigen) before httplib.h: httplib pulls in <resolv.h>, whose `_res` macro would
// rewrite Eigen's parameter names
#include "planner/serve/serve.h"

#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "sim/atomic_file.h"
#include "sim/error.h"

#ifndef GRASPSIM_SERVE_ASSETS_DIR
#define GRASPSIM_SERVE_ASSETS_DIR ""
#endif

namespace graspsim::serve {
namespace {

namespace fs = std::filesystem;

std::string ContentType(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".yaml" || ext == ".yml" || ext == ".txt" || ext == ".obj" || ext == ".csv")
    return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

void Error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  std::string escaped;
  for (char ch : message) {
    if (ch == '"' || ch == '\\') escaped += '\\';
    if (static_cast<unsigned char>(ch) >= 0x20 && static_cast<unsigned char>(ch) < 0x7f) escaped += ch;
  }
  res.set_content("{\"error\": \"" + escaped + "\"}", "application/json");
}

// a GET of a file under root: ServedFile decides, 404 otherwise
void SendFile(const std::string& root, const std::string& relative, httplib::Response& res) {
  const std::optional<std::string> file = ServedFile(root, relative);
  if (!file) return Error(res, 404, "not found (only the page's files and the scene folder are served)");
  res.set_content(sim::ReadWholeFile(*file), ContentType(*file).c_str());
}

}  // namespace

std::string DefaultAssetsDir() { return GRASPSIM_SERVE_ASSETS_DIR; }

struct Server::Impl {
  Session& session;
  ServeOptions options;
  httplib::Server http;
  bool bound = false;
  // Stop may come before Run has started listening (httplib's stop does nothing then)
  std::atomic<bool> stop_requested{false}, run_entered{false}, run_done{false};

  Impl(Session& s, const ServeOptions& o) : session(s), options(o) {
    if (options.assets_dir.empty()) options.assets_dir = DefaultAssetsDir();
    const std::string page = (fs::path(options.assets_dir) / "page").string();
    const std::string three = (fs::path(options.assets_dir) / "node_modules" / "three").string();
    // SO_REUSEADDR (a restart binds at once) but not httplib's default SO_REUSEPORT, with which a
    // second server on the same port would bind too and share its connections
    http.set_socket_options([](socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    http.set_payload_max_length(options.max_body_bytes);
    http.set_read_timeout(10, 0);
    http.set_write_timeout(30, 0);
    http.set_keep_alive_max_count(1000);
    const auto api = [this](const httplib::Request& req, httplib::Response& res) {
      const Response r = session.Handle(req.method, req.path, req.body);
      res.status = r.status;
      res.set_content(r.body, r.content_type.c_str());
      res.set_header("Cache-Control", "no-store");
    };
    http.Get("/api/.*", api);
    http.Post("/api/.*", api);
    http.Put("/api/.*", api);
    http.Delete("/api/.*", api);
    http.Patch("/api/.*", api);
    http.Get("/files/(.*)", [this](const httplib::Request& req, httplib::Response& res) {
      SendFile(session.scene_dir(), req.matches[1], res);
    });
    http.Get("/vendor/three/(.*)", [three](const httplib::Request& req, httplib::Response& res) {
      SendFile(three, req.matches[1], res);
    });
    http.Get("/", [page](const httplib::Request&, httplib::Response& res) {
      SendFile(page, "index.html", res);
    });
    http.Get("/(.*)", [page](const httplib::Request& req, httplib::Response& res) {
      SendFile(page, req.matches[1], res);
    });
    http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return;
      if (res.status == 413) return Error(res, 413, "request body too large");
      Error(res, res.status, "bad request");
    });
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          std::string what = "internal error";
          try {
            std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            what += std::string(": ") + e.what();
          } catch (...) {
          }
          Error(res, 500, what);
        });
  }
};

Server::Server(Session& session, const ServeOptions& options)
    : impl_(std::make_unique<Impl>(session, options)) {}

Server::~Server() { Stop(); }

int Server::Bind() {
  const ServeOptions& o = impl_->options;
  int port = o.port;
  if (o.port == 0) {
    port = impl_->http.bind_to_any_port(o.host.c_str());
  } else if (!impl_->http.bind_to_port(o.host.c_str(), o.port)) {
    port = -1;
  }
  if (port <= 0)
    throw InputError("serve: cannot listen on " + o.host + ":" + std::to_string(o.port) +
                     " (in use, or not an address of this machine)");
  impl_->bound = true;
  return port;
}

void Server::Run() {
  if (!impl_->bound) throw InputError("serve: Bind before Run");
  impl_->run_entered.store(true);
  if (!impl_->stop_requested.load()) impl_->http.listen_after_bind();
  impl_->run_done.store(true);
}

void Server::Stop() {
  Impl& m = *impl_;
  m.stop_requested.store(true);
  if (!m.run_entered.load()) return;  // Run will not listen
  // Run is about to listen or listening: wait until it does, then stop it
  while (!m.http.is_running() && !m.run_done.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  m.http.stop();
}

void Serve(const ServeOptions& options, const std::atomic<bool>& stop,
           const std::function<void(const std::string& url)>& on_ready) {
  Session session(options);
  Server server(session, options);
  const int port = server.Bind();
  std::thread http([&] { server.Run(); });
  const std::string host = options.host.find(':') != std::string::npos ? "[" + options.host + "]"
                                                                        : options.host;
  if (on_ready) on_ready("http://" + host + ":" + std::to_string(port) + "/");
  while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  // a running plan first (it returns within one sample), then the requests being answered
  session.Stop();
  server.Stop();
  http.join();
}

}  // namespace graspsim::serve
