// Which file a static GET may serve: only regular files inside the mount's root folder.

#include <filesystem>
#include <system_error>

#include "planner/serve/serve.h"

namespace graspsim::serve {

std::optional<std::string> ServedFile(const std::string& root, const std::string& url_path) {
  namespace fs = std::filesystem;
  if (url_path.empty() || url_path.size() > 1024) return std::nullopt;
  if (url_path.find('\0') != std::string::npos || url_path.find('\\') != std::string::npos)
    return std::nullopt;
  const fs::path relative(url_path);
  if (relative.is_absolute() || relative.has_root_name()) return std::nullopt;
  for (const fs::path& part : relative)
    if (part == "..") return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(base / relative, ec);
  if (ec || !fs::is_regular_file(file, ec)) return std::nullopt;
  // inside the root once links are resolved: every component of base is a prefix of file's
  auto b = base.begin(), f = file.begin();
  for (; b != base.end(); ++b, ++f)
    if (f == file.end() || *f != *b) return std::nullopt;
  return file.string();
}

}  // namespace graspsim::serve
