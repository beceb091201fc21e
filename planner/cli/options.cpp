// Option values the subcommands share: points and image sizes.
#include <cmath>
#include <regex>
#include <sstream>
#include <vector>

#include "planner/cli/commands.h"
#include "sim/error.h"

namespace graspsim::cli {

Eigen::Vector3d ParsePoint(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) v.push_back(NAN);
    } catch (const std::exception&) {
      v.push_back(NAN);
    }
  }
  if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    throw InputError(option + ": expected three numbers x,y,z (was '" + text + "')");
  return {v[0], v[1], v[2]};
}

std::pair<int, int> ParseSize(const std::string& text, const std::string& option) {
  static const std::regex pattern(R"(^\s*(\d{1,5})\s*[xX]\s*(\d{1,5})\s*$)");
  std::smatch m;
  if (std::regex_match(text, m, pattern)) {
    const int w = std::stoi(m[1]), h = std::stoi(m[2]);
    if (w >= 16 && h >= 16 && w <= 8192 && h <= 8192) return {w, h};
  }
  throw InputError(option + ": expected WIDTHxHEIGHT with each between 16 and 8192 pixels (was \"" +
                   text + "\")");
}

}  // namespace graspsim::cli
