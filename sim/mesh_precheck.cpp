#include "sim/mesh_precheck.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <vector>

#include "sim/error.h"

namespace graspsim::sim {
namespace {

using u64 = std::uint64_t;
constexpr u64 kU64Max = std::numeric_limits<u64>::max();

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Str(u64 n) { return std::to_string(n); }

u64 SaturatingMul(u64 a, u64 b) { return (b != 0 && a > kU64Max / b) ? kU64Max : a * b; }
u64 SaturatingAdd(u64 a, u64 b) { return a > kU64Max - b ? kU64Max : a + b; }

// Throws "path:line: FORMAT file: what" (no line when line <= 0). Out of line: GCC 12 warns
// falsely (-Wrestrict) when InputError's file:line constructor is inlined.
[[noreturn]] [[gnu::noinline]] void Fail(const std::string& path, int line,
                                         const std::string& format, const std::string& what) {
  std::string message = format;
  message += " file: ";
  message += what;
  throw InputError(path, line, message);
}

// The line as quoted in messages: at most 60 characters.
std::string Quote(std::string_view text) {
  std::string q(text.substr(0, 60));
  if (text.size() > 60) q += "...";
  return "'" + q + "'";
}

// One line of a text file: its text without the line end, its number (from 1), and whether the
// file ends inside it (no line end after it).
struct Line {
  std::string_view text;
  int number = 0;
  bool cut = false;
};

class LineReader {
 public:
  explicit LineReader(std::string_view bytes) : bytes_(bytes) {}
  bool Next(Line& line) {
    if (pos_ >= bytes_.size()) return false;
    std::size_t end = bytes_.find('\n', pos_);
    const bool has_end = end != std::string_view::npos;
    if (!has_end) end = bytes_.size();
    std::string_view text = bytes_.substr(pos_, end - pos_);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    line.text = text;
    line.number = ++number_;
    line.cut = !has_end;
    pos_ = has_end ? end + 1 : end;
    return true;
  }
  /// bytes left after the lines read so far
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Splits a line at white space into `out`; with hash_comments, '#' ends the line.
void Tokens(std::string_view text, bool hash_comments, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && IsSpace(text[i])) ++i;
    if (i >= text.size() || (hash_comments && text[i] == '#')) break;
    std::size_t j = i;
    while (j < text.size() && !IsSpace(text[j]) && !(hash_comments && text[j] == '#')) ++j;
    out.push_back(text.substr(i, j - i));
    i = j;
  }
}

std::string_view WithoutPlus(std::string_view t) {
  if (t.size() > 1 && t[0] == '+') t.remove_prefix(1);
  return t;
}

// A whole token as a real number: nullopt when it is not one; +-inf when it overflows.
std::optional<double> ParseReal(std::string_view t) {
  t = WithoutPlus(t);
  double value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (end != t.data() + t.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    return std::numeric_limits<double>::infinity();
  }
  if (ec != std::errc()) return std::nullopt;
  return value;
}

// A whole token as an integer, nullopt when it is not one (or does not fit 64 bits).
std::optional<long long> ParseInteger(std::string_view t) {
  t = WithoutPlus(t);
  long long value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return value;
}

// A whole token as a count; nullopt when it is not a non-negative integer, kU64Max when it is
// too large for 64 bits.
std::optional<u64> ParseCount(std::string_view t) {
  t = WithoutPlus(t);
  if (t.empty() || !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  u64 value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec == std::errc::result_out_of_range) return kU64Max;
  if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return value;
}

std::string CutNote(const Line& line) {
  return line.cut ? "; the file ends in this line: it looks cut short" : "";
}

// Refuses a coordinate token that is not a finite number.
void CheckCoordinate(const std::string& path, const Line& line, const std::string& format,
                     std::string_view token) {
  const std::optional<double> value = ParseReal(token);
  if (!value) {
    Fail(path, line.number, format,
         "cannot read coordinate " + Quote(token) + " as a number (in " + Quote(line.text) +
             ", expected a number" + CutNote(line) + ")");
  }
  if (!std::isfinite(*value)) {
    Fail(path, line.number, format,
         "vertex has a non-finite coordinate (was " + Quote(token) + ", expected a finite number)");
  }
}

// ---- OBJ: v lines need three finite coordinates, f lines three corners naming existing vertices

void CheckObj(const std::string& path, std::string_view bytes) {
  const std::string F = "OBJ";
  LineReader lines(bytes);
  Line line;
  std::vector<std::string_view> tok;
  long long vertices = 0;
  long long max_index = 0;
  int max_index_line = 0;
  while (lines.Next(line)) {
    Tokens(line.text, true, tok);
    if (tok.empty()) continue;
    if (tok[0] == "v") {
      if (tok.size() < 4) {
        Fail(path, line.number, F,
             "vertex has " + Str(tok.size() - 1) + " coordinates (was " + Quote(line.text) +
                 ", expected 3" + CutNote(line) + ")");
      }
      for (int c = 1; c <= 3; ++c) CheckCoordinate(path, line, F, tok[c]);
      ++vertices;
    } else if (tok[0] == "f") {
      if (tok.size() < 4) {
        Fail(path, line.number, F,
             "face has " + Str(tok.size() - 1) + " corners (was " + Quote(line.text) +
                 ", expected at least 3" + CutNote(line) + ")");
      }
      for (std::size_t c = 1; c < tok.size(); ++c) {
        const std::string_view corner = tok[c].substr(0, tok[c].find('/'));
        const std::optional<long long> index = ParseInteger(corner);
        if (!index || *index == 0) {
          Fail(path, line.number, F,
               "cannot read face corner " + Quote(tok[c]) + " as a vertex number (in " +
                   Quote(line.text) + ", expected 1, 2, ... or -1, -2, ..." + CutNote(line) + ")");
        }
        if (*index < 0 && -*index > vertices) {
          Fail(path, line.number, F,
               "face refers to a vertex before the first (was " + std::to_string(*index) +
                   ", expected -1 to -" + std::to_string(vertices) + ")");
        }
        if (*index > max_index) {
          max_index = *index;
          max_index_line = line.number;
        }
      }
    }
  }
  if (max_index > vertices) {
    Fail(path, max_index_line, F,
         "face refers to a missing vertex (was " + std::to_string(max_index) + ", expected 1 to " +
             std::to_string(vertices) + ": the file has " + std::to_string(vertices) +
             " vertices)");
  }
}

// ---- OFF: header counts against the bytes, then the vertex and face lines they announce

// The next line with a token (comments dropped); false at the end of the file.
bool NextTokens(LineReader& lines, Line& line, std::vector<std::string_view>& tok) {
  while (lines.Next(line)) {
    Tokens(line.text, true, tok);
    if (!tok.empty()) return true;
  }
  return false;
}

void CheckOff(const std::string& path, std::string_view bytes) {
  const std::string F = "OFF";
  LineReader lines(bytes);
  Line line;
  std::vector<std::string_view> tok;
  if (!NextTokens(lines, line, tok)) Fail(path, 0, F, "file has no header (expected 'OFF')");
  std::size_t t = 0;
  const std::string keyword = Lower(std::string(tok[0]));
  if (keyword.size() >= 3 && keyword.compare(keyword.size() - 3, 3, "off") == 0) {
    // 4OFF/nOFF (other dimensions) and binary OFF are left to the importer
    if (keyword.find('4') != std::string::npos || keyword.find('n') == 0 ||
        (tok.size() > 1 && Lower(std::string(tok[1])) == "binary")) {
      return;
    }
    t = 1;
  }
  // the counts follow the keyword, on its line or the next
  std::vector<u64> counts;
  int header_line = line.number;
  for (;;) {
    for (; t < tok.size() && counts.size() < 3; ++t) {
      const std::optional<u64> n = ParseCount(tok[t]);
      if (!n) {
        Fail(path, line.number, F,
             "cannot read the header's element counts (was " + Quote(line.text) +
                 ", expected 'vertices faces edges')");
      }
      counts.push_back(*n);
    }
    if (counts.size() >= 2) break;
    if (!NextTokens(lines, line, tok)) {
      Fail(path, line.number, F,
           "file ends in the header (expected the numbers of vertices and faces: the file looks "
           "cut short)");
    }
    header_line = line.number;
    t = 0;
  }
  const u64 num_vertices = counts[0];
  const u64 num_faces = counts[1];
  // the shortest vertex line is "0 0 0\n" (6 bytes), the shortest face line "3 0 1 2\n" (8)
  const u64 need = SaturatingAdd(SaturatingMul(num_vertices, 6), SaturatingMul(num_faces, 8));
  if (need > lines.remaining()) {
    Fail(path, header_line, F,
         "header declares more than the file can hold (was " + Str(num_vertices) +
             " vertices and " + Str(num_faces) + " faces, expected at most " +
             Str(lines.remaining() / 6) + " vertices in the " + Str(lines.remaining()) +
             " bytes after the header: the header is wrong or the file is cut short)");
  }
  const std::string expected =
      " (expected " + Str(num_vertices) + " vertices and " + Str(num_faces) + " faces";
  for (u64 v = 0; v < num_vertices; ++v) {
    if (!NextTokens(lines, line, tok)) {
      Fail(path, line.number, F,
           "file ends after " + Str(v) + " of " + Str(num_vertices) + " vertices" + expected +
               ": the file looks cut short)");
    }
    if (tok.size() < 3) {
      Fail(path, line.number, F,
           "vertex " + Str(v) + " has " + Str(tok.size()) + " coordinates (was " +
               Quote(line.text) + ", expected 3" + CutNote(line) + ")");
    }
    for (int c = 0; c < 3; ++c) CheckCoordinate(path, line, F, tok[c]);
  }
  for (u64 f = 0; f < num_faces; ++f) {
    if (!NextTokens(lines, line, tok)) {
      Fail(path, line.number, F,
           "file ends after " + Str(f) + " of " + Str(num_faces) + " faces" + expected +
               ": the file looks cut short)");
    }
    const std::optional<u64> corners = ParseCount(tok[0]);
    if (!corners || *corners < 3) {
      Fail(path, line.number, F,
           "face " + Str(f) + " has a bad number of corners (was " + Quote(tok[0]) +
               ", expected 3 or more" + CutNote(line) + ")");
    }
    if (*corners > tok.size() - 1) {
      Fail(path, line.number, F,
           "face " + Str(f) + " lists " + Str(tok.size() - 1) + " of its " + Str(*corners) +
               " corners (was " + Quote(line.text) + ", expected " + Str(*corners) +
               CutNote(line) + ")");
    }
    for (u64 c = 1; c <= *corners; ++c) {
      const std::optional<u64> index = ParseCount(tok[c]);
      if (!index || *index >= num_vertices) {
        Fail(path, line.number, F,
             "face " + Str(f) + " refers to a missing vertex (was " + Quote(tok[c]) +
                 ", expected 0 to " + Str(num_vertices == 0 ? 0 : num_vertices - 1) + ")");
      }
    }
  }
}

// ---- PLY: header, element counts against the bytes, then every element (ASCII or binary)

struct PlyProperty {
  std::string name;
  bool is_list = false;
  int size = 0;        ///< bytes of the scalar, or of the list's count
  int item_size = 0;   ///< bytes of a list item
  bool is_real = false;
  bool is_signed = false;
};

struct PlyElement {
  std::string name;
  u64 count = 0;
  int line = 0;
  std::vector<PlyProperty> properties;
};

// Bytes of a PLY scalar type name (0 when unknown); is_real for float/double.
int PlyTypeSize(std::string_view type, bool& is_real, bool& is_signed) {
  is_real = type == "float" || type == "float32" || type == "double" || type == "float64";
  is_signed = !(type == "uchar" || type == "uint8" || type == "ushort" || type == "uint16" ||
                type == "uint" || type == "uint32");
  if (type == "char" || type == "int8" || type == "uchar" || type == "uint8") return 1;
  if (type == "short" || type == "int16" || type == "ushort" || type == "uint16") return 2;
  if (type == "int" || type == "int32" || type == "uint" || type == "uint32" || type == "float" ||
      type == "float32") {
    return 4;
  }
  if (type == "double" || type == "float64") return 8;
  return 0;
}

bool IsFaceIndexList(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

bool IsCoordinate(const PlyElement& e, const PlyProperty& p) {
  return e.name == "vertex" && !p.is_list && (p.name == "x" || p.name == "y" || p.name == "z");
}

enum class PlyEncoding { kAscii, kLittle, kBig };

// Reads an unsigned or signed integer of `size` bytes at `p`.
long long ReadPlyInteger(const unsigned char* p, int size, bool is_signed, bool big_endian) {
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    const int b = big_endian ? i : size - 1 - i;
    v = (v << 8) | p[b];
  }
  if (is_signed && size < 8 && (v >> (8 * size - 1)) != 0) {
    return static_cast<long long>(v) - (1LL << (8 * size));
  }
  return static_cast<long long>(v);
}

double ReadPlyReal(const unsigned char* p, int size, bool big_endian) {
  unsigned char b[8];
  for (int i = 0; i < size; ++i) b[i] = big_endian ? p[size - 1 - i] : p[i];
  if (size == 4) {
    float f;
    std::memcpy(&f, b, 4);
    return f;
  }
  double d;
  std::memcpy(&d, b, 8);
  return d;
}

void CheckPlyBinary(const std::string& path, std::string_view bytes, std::size_t body,
                    const std::vector<PlyElement>& elements, bool big_endian) {
  const std::string F = "binary PLY";
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const u64 size = bytes.size();
  u64 pos = body;
  for (const PlyElement& e : elements) {
    for (u64 i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        const u64 at = pos;
        if (SaturatingAdd(pos, p.size) > size) {
          Fail(path, 0, F,
               "cut short at byte " + Str(size) + " in '" + e.name + "' " + Str(i) + " of " +
                   Str(e.count) + " (was " + Str(size) + " bytes, expected more: the file looks "
                   "cut short)");
        }
        if (!p.is_list) {
          if (IsCoordinate(e, p) && p.is_real && !std::isfinite(ReadPlyReal(data + at, p.size, big_endian))) {
            Fail(path, 0, F,
                 "vertex " + Str(i) + " has a non-finite coordinate " + p.name + " (at byte " +
                     Str(at) + ", expected a finite number)");
          }
          pos += p.size;
          continue;
        }
        const long long n = ReadPlyInteger(data + at, p.size, p.is_signed, big_endian);
        if (n < 0) {
          Fail(path, 0, F,
               "'" + e.name + "' " + Str(i) + " has a negative list length (was " +
                   std::to_string(n) + " at byte " + Str(at) + ", expected 0 or more)");
        }
        pos = SaturatingAdd(pos + p.size, SaturatingMul(static_cast<u64>(n), p.item_size));
        if (pos > size) {
          Fail(path, 0, F,
               "cut short at byte " + Str(size) + " in '" + e.name + "' " + Str(i) + " of " +
                   Str(e.count) + " (its list at byte " + Str(at) + " has " + std::to_string(n) +
                   " items, expected them in the file: the file looks cut short)");
        }
      }
    }
  }
}

void CheckPlyAscii(const std::string& path, std::string_view bytes, std::size_t body,
                   int body_line, const std::vector<PlyElement>& elements) {
  const std::string F = "PLY";
  LineReader lines(bytes.substr(body));
  Line line;
  std::vector<std::string_view> tok;
  u64 num_vertices = 0;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") num_vertices = e.count;
  }
  for (const PlyElement& e : elements) {
    for (u64 i = 0; i < e.count; ++i) {
      do {
        if (!lines.Next(line)) {
          Fail(path, body_line + line.number, F,
               "file ends after " + Str(i) + " of " + Str(e.count) + " '" + e.name +
                   "' elements (expected " + Str(e.count) + ": the file looks cut short)");
        }
        Tokens(line.text, false, tok);
      } while (tok.empty());
      Line at = line;
      at.number += body_line;
      std::size_t k = 0;
      for (const PlyProperty& p : e.properties) {
        const auto missing = [&] {
          Fail(path, at.number, F,
               "'" + e.name + "' " + Str(i) + " has too few values (was " + Quote(line.text) +
                   ", expected a value for '" + p.name + "'" + CutNote(line) + ")");
        };
        if (k >= tok.size()) missing();
        if (!p.is_list) {
          if (IsCoordinate(e, p)) {
            CheckCoordinate(path, at, F, tok[k]);
          } else if (!ParseReal(tok[k])) {
            Fail(path, at.number, F,
                 "cannot read '" + p.name + "' of '" + e.name + "' " + Str(i) + " (was " +
                     Quote(tok[k]) + ", expected a number" + CutNote(line) + ")");
          }
          ++k;
          continue;
        }
        const std::optional<u64> n = ParseCount(tok[k]);
        if (!n) {
          Fail(path, at.number, F,
               "cannot read the length of list '" + p.name + "' of '" + e.name + "' " + Str(i) +
                   " (was " + Quote(tok[k]) + ", expected 0, 1, 2, ...)");
        }
        ++k;
        if (*n > tok.size() - k) {
          Fail(path, at.number, F,
               "'" + e.name + "' " + Str(i) + " lists " + Str(tok.size() - k) + " of its " +
                   Str(*n) + " '" + p.name + "' (was " + Quote(line.text) + ", expected " +
                   Str(*n) + CutNote(line) + ")");
        }
        for (u64 j = 0; j < *n; ++j, ++k) {
          if (!IsFaceIndexList(e, p)) continue;
          const std::optional<u64> index = ParseCount(tok[k]);
          if (!index || *index >= num_vertices) {
            Fail(path, at.number, F,
                 "face " + Str(i) + " refers to a missing vertex (was " + Quote(tok[k]) +
                     ", expected 0 to " + Str(num_vertices == 0 ? 0 : num_vertices - 1) + ")");
          }
        }
      }
    }
  }
}

void CheckPly(const std::string& path, std::string_view bytes) {
  const std::string F = "PLY";
  LineReader lines(bytes);
  Line line;
  std::vector<std::string_view> tok;
  if (!lines.Next(line)) return;
  Tokens(line.text, false, tok);
  if (tok.empty() || tok[0] != "ply") {
    Fail(path, 1, F, "does not start with 'ply' (was " + Quote(line.text) + ", expected 'ply')");
  }
  std::optional<PlyEncoding> encoding;
  std::vector<PlyElement> elements;
  for (;;) {
    if (!lines.Next(line)) {
      Fail(path, line.number, F,
           "file ends in the header (expected 'end_header': the file looks cut short)");
    }
    Tokens(line.text, false, tok);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "format") {
      if (tok.size() < 2 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" &&
                             tok[1] != "binary_big_endian")) {
        Fail(path, line.number, F,
             "unknown format (was " + Quote(line.text) +
                 ", expected ascii, binary_little_endian or binary_big_endian)");
      }
      encoding = tok[1] == "ascii"                  ? PlyEncoding::kAscii
                 : tok[1] == "binary_little_endian" ? PlyEncoding::kLittle
                                                    : PlyEncoding::kBig;
    } else if (tok[0] == "element") {
      const std::optional<u64> n = tok.size() == 3 ? ParseCount(tok[2]) : std::nullopt;
      if (!n) {
        Fail(path, line.number, F,
             "cannot read the element line (was " + Quote(line.text) +
                 ", expected 'element NAME COUNT')");
      }
      elements.push_back({std::string(tok[1]), *n, line.number, {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) {
        Fail(path, line.number, F,
             "property before any element (was " + Quote(line.text) + ", expected 'element')");
      }
      PlyProperty p;
      bool ok = false;
      bool item_real = false, item_signed = false;
      if (tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        p.name = tok[4];
        p.size = PlyTypeSize(tok[2], p.is_real, p.is_signed);
        p.item_size = PlyTypeSize(tok[3], item_real, item_signed);
        ok = p.size > 0 && p.item_size > 0 && !p.is_real;
      } else if (tok.size() == 3) {
        p.name = tok[2];
        p.size = PlyTypeSize(tok[1], p.is_real, p.is_signed);
        ok = p.size > 0;
      }
      if (!ok) {
        Fail(path, line.number, F,
             "cannot read the property line (was " + Quote(line.text) +
                 ", expected 'property TYPE NAME' or 'property list INTEGER_TYPE TYPE NAME' "
                 "with types char, uchar, short, ushort, int, uint, float, double)");
      }
      elements.back().properties.push_back(p);
    }
  }
  if (!encoding) Fail(path, line.number, F, "header has no format line (expected 'format ascii 1.0')");
  const std::size_t body = bytes.size() - lines.remaining();
  // every element needs at least its smallest encoding: two characters per value in ASCII, the
  // scalar sizes (a list its count) in binary
  u64 need = 0;
  for (const PlyElement& e : elements) {
    u64 per = 0;
    for (const PlyProperty& p : e.properties) per += *encoding == PlyEncoding::kAscii ? 2 : p.size;
    need = SaturatingAdd(need, SaturatingMul(e.count, per));
    if (need > lines.remaining()) {
      Fail(path, e.line, F,
           "header declares more '" + e.name + "' elements than the file can hold (was " +
               Str(e.count) + ", expected at most " + Str(per == 0 ? 0 : lines.remaining() / per) +
               " in the " + Str(lines.remaining()) +
               " bytes after the header: the header is wrong or the file is cut short)");
    }
  }
  if (*encoding == PlyEncoding::kAscii) {
    CheckPlyAscii(path, bytes, body, line.number, elements);
  } else {
    CheckPlyBinary(path, bytes, body, elements, *encoding == PlyEncoding::kBig);
  }
}

// ---- STL: binary size against the header's triangle count, or ASCII facets to 'endsolid'

void CheckStlAscii(const std::string& path, std::string_view bytes) {
  const std::string F = "ASCII STL";
  LineReader lines(bytes);
  Line line;
  std::vector<std::string_view> tok;
  bool in_solid = false, in_facet = false;
  u64 facets = 0;
  int facet_vertices = 0;
  while (lines.Next(line)) {
    Tokens(line.text, false, tok);
    if (tok.empty()) continue;
    const std::string key = Lower(std::string(tok[0]));
    if (key == "solid") {
      in_solid = true;
    } else if (key == "endsolid") {
      in_solid = false;
    } else if (key == "facet") {
      in_facet = true;
      facet_vertices = 0;
    } else if (key == "vertex") {
      if (tok.size() < 4) {
        Fail(path, line.number, F,
             "vertex has " + Str(tok.size() - 1) + " coordinates (was " + Quote(line.text) +
                 ", expected 3" + CutNote(line) + ")");
      }
      for (int c = 1; c <= 3; ++c) CheckCoordinate(path, line, F, tok[c]);
      ++facet_vertices;
    } else if (key == "endfacet") {
      if (facet_vertices < 3) {
        Fail(path, line.number, F,
             "facet " + Str(facets) + " has " + std::to_string(facet_vertices) +
                 " vertices (expected 3)");
      }
      in_facet = false;
      ++facets;
    }
  }
  if (in_facet) {
    Fail(path, line.number, F,
         "file ends inside facet " + Str(facets) + " (expected 'endfacet' and 'endsolid': the "
         "file looks cut short)");
  }
  if (in_solid) {
    Fail(path, line.number, F,
         "file ends after " + Str(facets) + " facets without 'endsolid' (expected 'endsolid': the "
         "file looks cut short)");
  }
}

void CheckStl(const std::string& path, std::string_view bytes) {
  const u64 size = bytes.size();
  u64 count = 0;
  if (size >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);  // little endian, as the x86 and ARM hosts we run on
    count = n;
    if (84 + 50 * count == size) {
      const std::string F = "binary STL";
      for (u64 t = 0; t < count; ++t) {
        for (int k = 0; k < 9; ++k) {
          const u64 at = 84 + 50 * t + 12 + 4 * static_cast<u64>(k);
          float c;
          std::memcpy(&c, bytes.data() + at, 4);
          if (!std::isfinite(c)) {
            Fail(path, 0, F,
                 "triangle " + Str(t) + " has a non-finite coordinate (was " +
                     std::to_string(c) + " at byte " + Str(at) + ", expected a finite number)");
          }
        }
      }
      return;
    }
  }
  // assimp reads a file starting with "solid" as ASCII; binary files with such a header are told
  // apart by bytes no text has
  std::size_t first = 0;
  while (first < bytes.size() && (IsSpace(bytes[first]) || bytes[first] == '\n')) ++first;
  const bool solid = Lower(std::string(bytes.substr(first, 5))) == "solid";
  const std::string_view head = bytes.substr(0, std::min<std::size_t>(bytes.size(), 512));
  const bool text = std::all_of(head.begin(), head.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 32 || c == '\n' || IsSpace(c);
  });
  if (solid && text) {
    CheckStlAscii(path, bytes);
    return;
  }
  const std::string F = "binary STL";
  if (size < 84) {
    Fail(path, 0, F,
         "shorter than its 84-byte header (was " + Str(size) +
             " bytes, expected 84 + 50 per triangle; an ASCII STL starts with 'solid')");
  }
  const u64 expected = 84 + 50 * count;
  if (size < expected) {
    Fail(path, 0, F,
         "cut short after triangle " + Str((size - 84) / 50) + " of " + Str(count) + " (was " +
             Str(size) + " bytes, expected 84 + 50 x " + Str(count) + " = " + Str(expected) + ")");
  }
  Fail(path, 0, F,
       "longer than its header's triangle count says (was " + Str(size) + " bytes, expected 84 + "
       "50 x " + Str(count) + " = " + Str(expected) + ")");
}

}  // namespace

MeshFormat MeshFormatOfExtension(const std::string& path_or_extension) {
  std::string ext = Lower(std::filesystem::path(path_or_extension).extension().string());
  if (ext.empty()) ext = "." + Lower(path_or_extension);
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".stl") return MeshFormat::kStl;
  return MeshFormat::kOther;
}

std::string MeshFormatName(const std::string& path_or_extension) {
  switch (MeshFormatOfExtension(path_or_extension)) {
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kOff:
      return "OFF";
    case MeshFormat::kPly:
      return "PLY";
    case MeshFormat::kStl:
      return "STL";
    case MeshFormat::kOther:
      break;
  }
  std::string ext = Lower(std::filesystem::path(path_or_extension).extension().string());
  if (ext == ".dae" || ext == ".zae") return "COLLADA";
  if (ext == ".gltf" || ext == ".glb") return "glTF";
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return ext.empty() ? "mesh" : ext;
}

void PrecheckMeshBytes(const std::string& path, std::string_view bytes) {
  switch (MeshFormatOfExtension(path)) {
    case MeshFormat::kObj:
      return CheckObj(path, bytes);
    case MeshFormat::kOff:
      return CheckOff(path, bytes);
    case MeshFormat::kPly:
      return CheckPly(path, bytes);
    case MeshFormat::kStl:
      return CheckStl(path, bytes);
    case MeshFormat::kOther:
      return;
  }
}

}  // namespace graspsim::sim
