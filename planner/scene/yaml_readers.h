#pragma once
// The typed YAML readers of the scene file, shared with the study file (planner/scene/study.cpp):
// private to planner/scene (yaml-cpp stays out of every public header). Each reader validates one
// value and throws InputError "file:line: key.path: expected ... (was ...)"; a Section lists its
// keys, so an unknown key is an error with a did-you-mean suggestion.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hand/hand_tables.h"
#include "planner/scene/scene.h"
#include "sim/error.h"

namespace graspsim::planner::yaml_readers {

namespace fs = std::filesystem;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kMm = 1e-3;

/// What every reader needs: the file name for messages, where relative paths start, and the
/// length unit of unsuffixed lengths.
struct Context {
  std::string file;
  fs::path base_dir;
  double metres_per_unit = 1.0;
  std::string document = "scene";  ///< what the file is, in "missing required key" messages
};

/// A value in the document: the node, its dotted path (e.g. "planner.threads") and its line.
struct Value {
  YAML::Node node;
  std::string path;
  int line = 0;
};

inline int LineOf(const YAML::Node& node, int fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? fallback : mark.line + 1;
}

/// Text safe to print: control bytes become \xNN (UTF-8 passes through).
inline std::string Printable(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c >= 0x20 && c != 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* kHex = "0123456789abcdef";
      out.append("\\x").append(1, kHex[c >> 4]).append(1, kHex[c & 15]);
    }
  }
  return out;
}

inline std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: {
      // long values (a pasted blob, a binary file read as YAML) are cut short
      const std::string text = Printable(node.Scalar());
      std::string out = "\"";
      out.append(text.size() <= 60 ? text : text.substr(0, 57) + "...");
      return out.append("\"");
    }
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size()) + " item" + (node.size() == 1 ? "" : "s");
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Null:
      return "empty";
    default:
      return "undefined";
  }
}

/// "file:line: what" (line omitted when <= 0), as InputError(file, line, what) formats it;
/// built here with appends, which avoids GCC 12's false -Wrestrict on `"literal" + string&&`.
inline std::string Located(const std::string& file, int line, const std::string& what) {
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  if (out.empty()) return what;
  return out.append(": ").append(what);
}

[[noreturn]] inline void Fail(const std::string& file, int line, const std::string& what) {
  throw InputError(Located(file, line, what));
}

[[noreturn]] inline void Fail(const Context& ctx, int line, const std::string& what) {
  Fail(ctx.file, line, what);
}

[[noreturn]] inline void Expected(const Context& ctx, const Value& v, const std::string& expected) {
  Fail(ctx, v.line, v.path + ": expected " + expected + " (was " + Describe(v.node) + ")");
}

/// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
inline int EditDistance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

/// The closest candidate to `word` (case, spaces, '_' and '-' ignored), or "" when none is
/// close: within an edit distance of about a third of its length, or starting with `word`.
inline std::string Suggest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string w = hand::NormalisedName(word);
  std::string best;
  int best_distance = std::numeric_limits<int>::max();
  for (const std::string& c : candidates) {
    const std::string n = hand::NormalisedName(c);
    int d = EditDistance(w, n);
    const int limit = std::clamp(static_cast<int>(n.size()) / 3, 1, 3);
    if (d > limit && !(w.size() >= 3 && n.rfind(w, 0) == 0)) continue;
    if (n.rfind(w, 0) == 0) d = std::min(d, limit);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

inline std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string s = Suggest(word, candidates);
  return s.empty() ? "" : "; did you mean \"" + s + "\"?";
}

inline std::string JoinQuoted(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

/// A mapping section with a fixed set of keys: unknown and duplicate keys are rejected on
/// construction; Get/Require look keys up with their lines.
class Section {
 public:
  Section(const Context& ctx, const Value& v, std::vector<std::string> keys)
      : ctx_(ctx), path_(v.path), line_(v.line), keys_(std::move(keys)) {
    if (!v.node.IsMap()) Expected(ctx, v, "a mapping with keys " + JoinQuoted(keys_));
    for (auto it = v.node.begin(); it != v.node.end(); ++it) {
      const int key_line = LineOf(it->first, line_);
      if (!it->first.IsScalar()) {
        Fail(ctx, key_line, Prefix() + "keys must be plain names (was " + Describe(it->first) + ")");
      }
      const std::string key = it->first.Scalar();
      if (std::find(keys_.begin(), keys_.end(), key) == keys_.end()) {
        Fail(ctx, key_line,
             Prefix() + "unknown key \"" + key + "\"" + DidYouMean(key, keys_) +
                 " (expected one of " + JoinQuoted(keys_) + ")");
      }
      if (entries_.count(key)) {
        Fail(ctx, key_line,
             Prefix() + "duplicate key \"" + key + "\" (first given on line " +
                 std::to_string(entries_[key].line) + ")");
      }
      entries_[key] = Value{it->second, Child(key), LineOf(it->second, key_line)};
      // a value's line is where the value starts; for an empty value use the key's line
      if (it->second.IsNull()) entries_[key].line = key_line;
      key_lines_[key] = key_line;
    }
  }

  bool Has(const std::string& key) const { return entries_.count(key) > 0; }

  std::optional<Value> Get(const std::string& key) const {
    auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }

  Value Require(const std::string& key) const {
    auto it = entries_.find(key);
    if (it == entries_.end()) {
      Fail(ctx_, line_,
           (path_.empty() ? ctx_.document : path_) + ": missing required key \"" + key +
               "\"");
    }
    return it->second;
  }

  int KeyLine(const std::string& key) const {
    auto it = key_lines_.find(key);
    return it == key_lines_.end() ? line_ : it->second;
  }

  int line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string Prefix() const { return path_.empty() ? "" : path_ + ": "; }
  std::string Child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  const Context& ctx_;
  std::string path_;
  int line_;
  std::vector<std::string> keys_;
  std::map<std::string, Value> entries_;
  std::map<std::string, int> key_lines_;
};

// ---- scalar readers -------------------------------------------------------------------------

inline std::string String(const Context& ctx, const Value& v) {
  if (!v.node.IsScalar() || v.node.Scalar().empty()) Expected(ctx, v, "a non-empty string");
  return v.node.Scalar();
}

inline bool Bool(const Context& ctx, const Value& v) {
  static const std::set<std::string> kTrue = {"true", "True", "TRUE", "yes", "Yes", "on", "On"};
  static const std::set<std::string> kFalse = {"false", "False", "FALSE", "no", "No", "off", "Off"};
  if (v.node.IsScalar()) {
    if (kTrue.count(v.node.Scalar())) return true;
    if (kFalse.count(v.node.Scalar())) return false;
  }
  Expected(ctx, v, "true or false");
}

/// A finite number; `expected` describes the accepted range for messages.
inline double Number(const Context& ctx, const Value& v, const std::string& expected = "a finite number") {
  if (!v.node.IsScalar()) Expected(ctx, v, expected);
  std::string s = v.node.Scalar();
  std::string lower;
  for (char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const std::set<std::string> kSpecial = {".nan", ".inf", "+.inf", "-.inf", "nan",
                                                 "inf",  "-inf", "+inf",  "infinity"};
  if (kSpecial.count(lower)) Expected(ctx, v, expected + "; NaN and infinity are not allowed");
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) Expected(ctx, v, expected);
  if (!std::isfinite(x)) Expected(ctx, v, expected + "; NaN and infinity are not allowed");
  return x;
}

/// A finite number in [lo, hi] (open ends when the flags say so).
inline double NumberIn(const Context& ctx, const Value& v, double lo, double hi, bool lo_open,
                bool hi_open, const std::string& expected) {
  const double x = Number(ctx, v, expected);
  const bool ok = (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  if (!ok) Expected(ctx, v, expected);
  return x;
}

inline double Positive(const Context& ctx, const Value& v, const std::string& unit = "") {
  return NumberIn(ctx, v, 0, std::numeric_limits<double>::max(), true, false,
                  "a positive number" + unit);
}

/// An integer in [lo, hi]: `expected` for a value that is no integer at all, `in_range` for
/// one outside the range (e.g. "a positive integer" and "a positive integer no larger than 64").
inline long long Integer(const Context& ctx, const Value& v, long long lo, long long hi,
                  const std::string& expected, const std::string& in_range = "") {
  if (!v.node.IsScalar()) Expected(ctx, v, expected);
  std::string s = v.node.Scalar();
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  long long x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) Expected(ctx, v, expected);
  if (x < lo || x > hi) Expected(ctx, v, in_range.empty() ? expected : in_range);
  return x;
}

inline int PositiveInt(const Context& ctx, const Value& v, int hi = std::numeric_limits<int>::max()) {
  const std::string range = hi == std::numeric_limits<int>::max()
                                ? "a positive integer"
                                : "a positive integer no larger than " + std::to_string(hi);
  return static_cast<int>(Integer(ctx, v, 1, hi, "a positive integer", range));
}

/// One of a fixed set of names, with a suggestion when the value is close to one.
template <typename E>
inline E Choice(const Context& ctx, const Value& v, const std::vector<std::pair<std::string, E>>& map) {
  std::vector<std::string> names;
  for (const auto& [name, e] : map) names.push_back(name);
  if (v.node.IsScalar()) {
    for (const auto& [name, e] : map) {
      if (name == v.node.Scalar()) return e;
    }
  }
  const std::string suggestion = v.node.IsScalar() ? DidYouMean(v.node.Scalar(), names) : "";
  Fail(ctx, v.line,
       v.path + ": expected one of " + JoinQuoted(names) + " (was " + Describe(v.node) + ")" +
           suggestion);
}

inline Value Item(const Value& list, size_t i) {
  const YAML::Node n = list.node[i];
  return Value{n, list.path + "[" + std::to_string(i) + "]", LineOf(n, list.line)};
}

/// A list of exactly `n` finite numbers.
inline std::vector<double> Numbers(const Context& ctx, const Value& v, size_t n,
                            const std::string& expected) {
  if (!v.node.IsSequence() || v.node.size() != n) Expected(ctx, v, expected);
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) out.push_back(Number(ctx, Item(v, i)));
  return out;
}

inline Eigen::Vector3d Vec3(const Context& ctx, const Value& v, const std::string& what = "[x, y, z]") {
  const auto x = Numbers(ctx, v, 3, "a list of 3 numbers " + what);
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

/// A point or length vector in the file's units, returned in metres.
inline Eigen::Vector3d Point(const Context& ctx, const Value& v) {
  return Vec3(ctx, v) * ctx.metres_per_unit;
}

/// A non-zero direction, returned as a unit vector.
inline Eigen::Vector3d Direction(const Context& ctx, const Value& v) {
  const Eigen::Vector3d d = Vec3(ctx, v, "[x, y, z] (a direction)");
  if (d.norm() < 1e-12) Expected(ctx, v, "a non-zero direction [x, y, z]");
  return d.normalized();
}

/// A file path, resolved against the scene's folder, that must name an existing file.
inline std::string ExistingFile(const Context& ctx, const Value& v, const std::string& what) {
  const std::string given = String(ctx, v);
  fs::path p(given);
  if (p.is_relative()) p = ctx.base_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    Fail(ctx, v.line, v.path + ": " + what + " not found: " + p.string() + " (was \"" + given + "\")");
  }
  if (fs::is_directory(p, ec)) {
    Fail(ctx, v.line,
         v.path + ": expected a " + what + " (was \"" + given + "\", a directory)");
  }
  return fs::absolute(p, ec).lexically_normal().string();
}

/// The document of a YAML file's text; throws InputError "file:line: invalid YAML: ..." (binary
/// data, e.g. a mesh given by mistake, is reported as such).
inline YAML::Node LoadYaml(const Context& ctx, const std::string& text) {
  if (text.find('\0') != std::string::npos)
    Fail(ctx, 0, "expected a YAML " + ctx.document + " file (found binary data: is this a mesh?)");
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(ctx, e.mark.is_null() ? 0 : e.mark.line + 1, "invalid YAML: " + Printable(e.msg));
  }
}

/// The length units a file may name.
inline const std::vector<std::pair<std::string, LengthUnit>>& UnitChoices() {
  static const std::vector<std::pair<std::string, LengthUnit>> k = {
      {"m", LengthUnit::kMetre},
      {"cm", LengthUnit::kCentimetre},
      {"mm", LengthUnit::kMillimetre},
      {"inch", LengthUnit::kInch}};
  return k;
}

}  // namespace graspsim::planner::yaml_readers
