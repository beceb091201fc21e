// libFuzzer target: the browser session's API requests (serve::CheckApiRequest: parsing and
// checking, before any session acts). The input is "METHOD\nPATH\nBODY". The answer must be a
// status with a JSON body; nothing may throw or crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "planner/serve/serve.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t a = text.find('\n');
  const std::size_t b = a == std::string::npos ? a : text.find('\n', a + 1);
  const std::string method = text.substr(0, a);
  const std::string path = a == std::string::npos ? "" : text.substr(a + 1, b - a - 1);
  const std::string body = b == std::string::npos ? "" : text.substr(b + 1);
  const graspsim::serve::Response r = graspsim::serve::CheckApiRequest(method, path, body);
  if (r.status < 200 || r.status > 499) std::abort();  // a parse is 200 or a 4xx, never a 5xx
  return 0;
}
