// Study file parser: the scene file's readers (yaml_readers.h), one Section per mapping, so
// every message is "file:line: key: ..." with a did-you-mean for unknown keys.

#include "planner/scene/study.h"

#include <glob.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iomanip>
#include <sstream>

#include "hand/hand_tables.h"
#include "planner/scene/yaml_readers.h"
#include "sim/error.h"

namespace graspsim::planner {
namespace {

using namespace yaml_readers;  // NOLINT: the readers are this file's vocabulary

// a part mesh and the metres per unit of its coordinates
struct PartFile {
  std::string mesh;
  std::optional<double> scale;  // unset: the scene's own
};

// the job dimension of approaches: a point (file units), a suggestion, or the scene's own
struct ApproachChoice {
  std::optional<Eigen::Vector3d> point;
  int suggested = 0;
};

std::vector<std::string> Glob(const Context& ctx, const Value& v) {
  std::string pattern = String(ctx, v);
  if (fs::path(pattern).is_relative()) pattern = (ctx.base_dir / pattern).string();
  glob_t found = {};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &found);
  std::vector<std::string> out;
  for (std::size_t i = 0; rc == 0 && i < found.gl_pathc; ++i) {
    if (!fs::is_directory(found.gl_pathv[i])) out.push_back(found.gl_pathv[i]);
  }
  globfree(&found);
  if (out.empty()) {
    Fail(ctx, v.line, v.path + ": no mesh file matches (was \"" + v.node.Scalar() +
                          "\", expected a pattern matching at least one file)");
  }
  return out;  // glob sorts its matches
}

std::vector<PartFile> ReadParts(const Context& ctx, const Value& v) {
  std::vector<PartFile> parts;
  if (v.node.IsSequence()) {
    if (v.node.size() == 0) Expected(ctx, v, "a non-empty list of mesh files");
    for (std::size_t i = 0; i < v.node.size(); ++i)
      parts.push_back({ExistingFile(ctx, Item(v, i), "mesh file"), std::nullopt});
    return parts;
  }
  const Section s(ctx, v, {"glob", "files", "units"});
  std::optional<double> scale;
  if (auto u = s.Get("units")) scale = MetresPerUnit(Choice(ctx, *u, UnitChoices()));
  if (auto g = s.Get("glob"))
    for (const std::string& f : Glob(ctx, *g)) parts.push_back({f, scale});
  if (auto f = s.Get("files")) {
    if (!f->node.IsSequence() || f->node.size() == 0) Expected(ctx, *f, "a non-empty list of mesh files");
    for (std::size_t i = 0; i < f->node.size(); ++i)
      parts.push_back({ExistingFile(ctx, Item(*f, i), "mesh file"), scale});
  }
  if (parts.empty()) Fail(ctx, v.line, v.path + ": give \"glob\" or \"files\"");
  return parts;
}

std::vector<std::string> ReadGrips(const Context& ctx, const Value& v) {
  if (!v.node.IsSequence() || v.node.size() == 0) Expected(ctx, v, "a non-empty list of grip names");
  std::vector<std::string> grips;
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const Value item = Item(v, i);
    const std::string given = String(ctx, item);
    const std::string grip = hand::CanonicalGripName(given);
    if (grip.empty()) {
      Fail(ctx, item.line, item.path + ": unknown grip type \"" + given + "\"" +
                               DidYouMean(given, hand::GripNames()) + " (expected one of " +
                               JoinQuoted(hand::GripNames()) + ")");
    }
    grips.push_back(grip);
  }
  return grips;
}

std::vector<ApproachChoice> ReadApproaches(const Context& ctx, const Value& v) {
  std::vector<ApproachChoice> out;
  if (v.node.IsSequence()) {
    if (v.node.size() == 0) Expected(ctx, v, "a non-empty list of points [x, y, z]");
    for (std::size_t i = 0; i < v.node.size(); ++i) out.push_back({Vec3(ctx, Item(v, i)), 0});
    return out;
  }
  const Section s(ctx, v, {"suggested"});
  const int k = PositiveInt(ctx, s.Require("suggested"), 100);
  for (int i = 1; i <= k; ++i) out.push_back({std::nullopt, i});
  return out;
}

// a folder-safe name: letters, digits, '-' and '_' only
std::string Slug(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    out += keep ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '_';
  }
  return out;
}

std::string PointText(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << p.x() << "," << p.y() << "," << p.z();
  return s.str();
}

}  // namespace

StudySpec ParseStudy(const std::string& yaml_text, const std::string& name_for_messages,
                     const std::string& base_dir) {
  Context ctx;
  ctx.file = name_for_messages;
  ctx.base_dir = base_dir.empty() ? fs::current_path() : fs::path(base_dir);
  ctx.document = "study";
  const YAML::Node root = LoadYaml(ctx, yaml_text);
  const Value top{root, "", LineOf(root, 1)};
  if (!root.IsMap()) {
    Fail(ctx, top.line, "expected a study: a mapping with \"scenes\" or \"template\" and "
                        "\"parts\" (was " + Describe(root) + ")");
  }
  const Section s(ctx, top,
                  {"name", "description", "scenes", "template", "parts", "grips", "approaches",
                   "planner", "shake"});
  StudySpec study;
  study.file = name_for_messages;
  study.name = fs::path(name_for_messages).stem().string();
  if (auto x = s.Get("name")) study.name = String(ctx, *x);
  if (auto x = s.Get("description")) String(ctx, *x);

  // the base scenes: each scene file, or the template once per part
  std::vector<SceneSpec> bases;
  const auto scenes = s.Get("scenes");
  const auto templ = s.Get("template");
  if (scenes && templ)
    Fail(ctx, templ->line, "template: give \"scenes\" or \"template\", not both");
  if (scenes) {
    if (s.Has("parts")) Fail(ctx, s.KeyLine("parts"), "parts: only with \"template\" (was given with \"scenes\")");
    if (!scenes->node.IsSequence() || scenes->node.size() == 0)
      Expected(ctx, *scenes, "a non-empty list of scene files");
    for (std::size_t i = 0; i < scenes->node.size(); ++i)
      bases.push_back(LoadScene(ExistingFile(ctx, Item(*scenes, i), "scene file")));
  } else if (templ) {
    const SceneSpec t = LoadScene(ExistingFile(ctx, *templ, "template scene"));
    for (const PartFile& p : ReadParts(ctx, s.Require("parts"))) {
      SceneSpec scene = t;
      scene.part.mesh = p.mesh;
      if (p.scale) scene.part.mesh_scale = *p.scale;
      scene.name = fs::path(p.mesh).stem().string();
      bases.push_back(std::move(scene));
    }
  } else {
    Fail(ctx, top.line, "study: missing required key \"scenes\" or \"template\"");
  }

  std::vector<std::string> grips;
  if (auto x = s.Get("grips")) grips = ReadGrips(ctx, *x);
  std::vector<ApproachChoice> approaches;
  if (auto x = s.Get("approaches")) approaches = ReadApproaches(ctx, *x);
  std::optional<int> grasps;
  std::optional<double> time_s;
  std::optional<std::uint64_t> seed;
  if (auto x = s.Get("planner")) {
    const Section p(ctx, *x, {"grasps", "time_s", "seed"});
    if (auto g = p.Get("grasps")) grasps = PositiveInt(ctx, *g);
    if (auto t = p.Get("time_s")) time_s = Positive(ctx, *t, " of seconds");
    if (auto d = p.Get("seed"))
      seed = static_cast<std::uint64_t>(Integer(ctx, *d, 0, std::numeric_limits<long long>::max(),
                                                "an integer >= 0", "an integer >= 0"));
  }

  // shake: N shakes the best N usable grasps of every job (0: none), over the scenes' own
  std::optional<int> shake;
  if (auto x = s.Get("shake"))
    shake = static_cast<int>(Integer(ctx, *x, 0, 1000, "an integer from 0 to 1000"));

  for (const SceneSpec& base : bases) {
    const std::vector<std::string> job_grips = grips.empty() ? std::vector<std::string>{base.grip} : grips;
    const std::vector<ApproachChoice> job_approaches =
        approaches.empty() ? std::vector<ApproachChoice>{ApproachChoice{}} : approaches;
    for (const std::string& grip : job_grips) {
      for (const ApproachChoice& a : job_approaches) {
        StudyJob job;
        job.scene = base;
        job.scene.grip = grip;
        job.part = base.part.mesh;
        job.grip = grip;
        job.approach = "scene";
        std::string tag = "a";
        if (a.point || a.suggested) {
          ApproachSpec spec;
          spec.line = base.approach ? base.approach->line : 0;
          if (a.point) {
            spec.kind = ApproachSpec::Kind::kPoint;
            spec.p_PA = *a.point * MetresPerUnit(base.units);
            job.approach = "point " + PointText(*a.point);
            tag = "p" + std::to_string(&a - job_approaches.data() + 1);
          } else {
            spec.kind = ApproachSpec::Kind::kSuggested;
            spec.suggested = a.suggested;
            job.approach = "suggested " + std::to_string(a.suggested);
            tag = "s" + std::to_string(a.suggested);
          }
          job.scene.approach = spec;
        }
        if (grasps || time_s) {
          job.scene.planner.grasps = grasps;
          job.scene.planner.time_s = time_s;
        }
        if (seed) job.scene.planner.seed = *seed;
        if (shake) {
          job.scene.shake.enabled = *shake > 0;
          job.scene.shake.top = *shake;
        }
        job.scene.planner.threads = 1;  // the batch runs jobs side by side
        job.scene.output.png = false;   // a study's results are tables, not pictures
        std::ostringstream id;
        id << std::setw(4) << std::setfill('0') << study.jobs.size() << "-" << Slug(base.name)
           << "-" << Slug(grip.empty() ? "nogrip" : grip) << "-" << tag;
        job.id = id.str();
        study.jobs.push_back(std::move(job));
      }
    }
  }
  return study;
}

StudySpec LoadStudy(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, 0, "study file not found");
  if (fs::is_directory(path, ec)) Fail(path, 0, "expected a study file (was a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open the study file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseStudy(text.str(), path, fs::absolute(fs::path(path), ec).parent_path().string());
}

}  // namespace graspsim::planner
