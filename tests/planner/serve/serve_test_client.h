#pragma once
// A session and its server on a free loopback port for the serve tests, and raw HTTP requests
// (bytes as written, so a test controls every character of the request line).

// serve.h (Eigen) before httplib.h, whose <resolv.h> defines a `_res` macro Eigen's names clash with
#include "planner/serve/serve.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace graspsim::serve::testing {

inline const std::string kScenes = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/";

/// A session on `scene` served on 127.0.0.1 at a free port until destroyed.
class Served {
 public:
  explicit Served(const std::string& scene, const std::string& out_dir = "",
                  std::size_t max_body = 64 * 1024) {
    options_.scene = scene;
    options_.port = 0;
    options_.threads = 2;
    options_.out_dir = out_dir;
    options_.max_body_bytes = max_body;
    session_ = std::make_unique<Session>(options_);
    server_ = std::make_unique<Server>(*session_, options_);
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Run(); });
  }
  ~Served() {
    session_->Stop();
    server_->Stop();
    thread_.join();
  }
  int port() const { return port_; }
  Session& session() { return *session_; }
  httplib::Client Client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(120, 0);
    return c;
  }

 private:
  ServeOptions options_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<Server> server_;
  int port_ = 0;
  std::thread thread_;
};

/// Sends `request` (a whole HTTP request) to 127.0.0.1:port and returns the answer: its status
/// line, headers and Content-Length bytes of body (the connection may stay open after it).
inline std::string RawRequest(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return "";
  }
  for (std::size_t sent = 0; sent < request.size();) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  std::string answer;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) {
    answer.append(buffer, n);
    const std::size_t end = answer.find("\r\n\r\n");
    if (end == std::string::npos) continue;
    std::size_t length = 0;
    std::string lower = answer.substr(0, end);
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (const std::size_t at = lower.find("\r\ncontent-length:"); at != std::string::npos)
      length = std::stoul(lower.substr(at + 18));
    if (answer.size() >= end + 4 + length) break;
  }
  ::close(fd);
  return answer;
}

/// The status code of a raw answer ("HTTP/1.1 404 Not Found" -> 404; 0 when none).
inline int StatusOf(const std::string& answer) {
  if (answer.rfind("HTTP/1.", 0) != 0 || answer.size() < 12) return 0;
  return std::stoi(answer.substr(9, 3));
}

/// The body of a JSON answer (null when it is not JSON).
inline nlohmann::json JsonOf(const httplib::Result& r) {
  return r ? nlohmann::json::parse(r->body, nullptr, false) : nlohmann::json();
}

}  // namespace graspsim::serve::testing
