// graspsim, the Python module: each function converts its arguments, releases the GIL and calls
// the app:: library call the CLI calls (planner/app/app.h), then converts the plain result into
// Python values and numpy arrays. No pipeline lives here. InputError -> ValueError with the
// CLI's message; any other C++ failure -> RuntimeError.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "planner/app/app.h"
#include "planner/quality/quality.h"
#include "sim/error.h"

namespace py = pybind11;

namespace graspsim::python {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// ---- scene ------------------------------------------------------------------------------------

// A scene and its meshes, prepared once by the one mesh recipe on first use: the fields that
// decide the meshes (part, obstacles, units) are read-only from Python.
class Scene {
 public:
  explicit Scene(planner::SceneSpec spec) : spec_(std::move(spec)) {}

  planner::SceneSpec& spec() { return spec_; }
  const planner::SceneSpec& spec() const { return spec_; }

  // Call without the GIL: the first call prepares the meshes (with `threads` workers).
  std::shared_ptr<const app::SceneMeshes> Meshes() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!meshes_) meshes_ = std::make_shared<const app::SceneMeshes>(app::PrepareSceneMeshes(spec_));
    return meshes_;
  }

 private:
  planner::SceneSpec spec_;
  std::mutex mutex_;
  std::shared_ptr<const app::SceneMeshes> meshes_;
};
using ScenePtr = std::shared_ptr<Scene>;

ScenePtr LoadScene(const std::string& path) {
  planner::SceneSpec spec;
  {
    py::gil_scoped_release release;
    spec = planner::LoadScene(path);
  }
  return std::make_shared<Scene>(std::move(spec));
}

// A dict is written as indented JSON (JSON is YAML), one key per line, so messages name
// "<dict>:line" of that text and the key.
ScenePtr SceneFromDict(const py::dict& d, const std::string& base_dir) {
  const std::string text =
      py::module_::import("json").attr("dumps")(d, py::arg("indent") = 2).cast<std::string>();
  planner::SceneSpec spec;
  {
    py::gil_scoped_release release;
    spec = planner::ParseScene(text, "<dict>", base_dir);
  }
  return std::make_shared<Scene>(std::move(spec));
}

Eigen::Matrix4d Matrix(const Isometry3d& X) { return X.matrix(); }

// the part pose a scene's grasps are planned at (the assembly path's start when there is one)
Isometry3d PlanPartPose(const planner::SceneSpec& s) {
  return s.assembly_path.empty() ? s.part.X_WP : s.assembly_path.front();
}

// ---- grasps -----------------------------------------------------------------------------------

// x, y, z (m), qw, qx, qy, qz: the palm pose as grasps.json writes it
Eigen::Matrix<double, 7, 1> PoseRow(const planner::GraspResult& g) {
  Eigen::Matrix<double, 7, 1> row;
  row << g.p_WH, g.q_WH.w(), g.q_WH.x(), g.q_WH.y(), g.q_WH.z();
  return row;
}

// A plan's result: the planned scene (request, hand, ranked grasps, summary) and whether it was
// interrupted.
struct PlanOutcome {
  std::shared_ptr<const app::PlannedScene> plan;
  bool interrupted = false;
  const std::vector<planner::GraspResult>& grasps() const { return plan->result.grasps; }
};

template <class F>
py::array_t<double> Column(const PlanOutcome& r, F value) {
  py::array_t<double> out(static_cast<py::ssize_t>(r.grasps().size()));
  auto a = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < r.grasps().size(); ++i) a(i) = value(r.grasps()[i]);
  return out;
}

py::array_t<double> Poses(const PlanOutcome& r) {
  const py::ssize_t n = static_cast<py::ssize_t>(r.grasps().size());
  py::array_t<double> out({n, py::ssize_t{7}});
  auto a = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 7, 1> row = PoseRow(r.grasps()[i]);
    for (int k = 0; k < 7; ++k) a(i, k) = row(k);
  }
  return out;
}

py::array_t<double> Joints(const PlanOutcome& r) {
  const py::ssize_t n = static_cast<py::ssize_t>(r.grasps().size());
  const py::ssize_t dof = r.plan->hand.num_dofs();
  py::array_t<double> out({n, dof});
  auto a = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t k = 0; k < dof; ++k) a(i, k) = r.grasps()[i].joints(k);
  return out;
}

template <class T, class F>
py::array_t<T> Flags(const PlanOutcome& r, F value) {
  py::array_t<T> out(static_cast<py::ssize_t>(r.grasps().size()));
  auto a = out.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < r.grasps().size(); ++i) a(i) = value(r.grasps()[i]);
  return out;
}

// every contact of every grasp, one row each: grasp (row in the grasp arrays), id, position,
// normal, link
py::dict ContactTable(const PlanOutcome& r) {
  py::ssize_t k = 0;
  for (const planner::GraspResult& g : r.grasps()) k += static_cast<py::ssize_t>(g.contacts.size());
  py::array_t<std::int64_t> grasp(k), id(k);
  py::array_t<double> p({k, py::ssize_t{3}}), n({k, py::ssize_t{3}});
  py::list link;
  auto ga = grasp.mutable_unchecked<1>();
  auto ia = id.mutable_unchecked<1>();
  auto pa = p.mutable_unchecked<2>();
  auto na = n.mutable_unchecked<2>();
  py::ssize_t row = 0;
  for (std::size_t i = 0; i < r.grasps().size(); ++i) {
    for (const planner::Contact& c : r.grasps()[i].contacts) {
      ga(row) = static_cast<std::int64_t>(i);
      ia(row) = r.grasps()[i].id;
      for (int j = 0; j < 3; ++j) {
        pa(row, j) = c.p_W(j);
        na(row, j) = c.n_W(j);
      }
      link.append(c.link);
      ++row;
    }
  }
  py::dict out;
  out["grasp"] = grasp;
  out["id"] = id;
  out["position"] = p;
  out["normal"] = n;
  out["link"] = link;
  return out;
}

// ---- plan -------------------------------------------------------------------------------------

constexpr double kProgressPeriodS = 0.25;  // the Python callback at most 4 times a second

PlanOutcome Plan(const ScenePtr& scene, std::optional<int> grasps, std::optional<double> time_s,
                 std::optional<int> threads, std::optional<std::uint64_t> seed,
                 const py::object& progress, bool keep_rejected) {
  planner::SceneSpec spec = scene->spec();
  if (keep_rejected) spec.planner.rejected_examples = -1;  // `plan --keep-rejected`
  // the CLI's overrides: a count or a budget replaces both of the scene's limits
  if (grasps || time_s) {
    spec.planner.grasps = grasps;
    spec.planner.time_s = time_s;
  }
  if (threads) spec.planner.threads = *threads;
  if (seed) spec.planner.seed = *seed;
  std::atomic<bool> cancel{false};
  spec.planner.cancel = &cancel;

  // called by the planner from this thread (without the GIL) about every 0.1 s: Ctrl-C and
  // other signals are checked each time, the Python callback every kProgressPeriodS
  std::optional<py::error_already_set> error;
  double last_report = -std::numeric_limits<double>::infinity();
  const planner::PlanProgress report = [&](int done, double seconds) {
    py::gil_scoped_acquire gil;
    if (cancel.load()) return;
    if (PyErr_CheckSignals() != 0) {
      error.emplace();
      cancel.store(true);
      return;
    }
    if (progress.is_none() || seconds - last_report < kProgressPeriodS) return;
    last_report = seconds;
    try {
      progress(done, seconds);
    } catch (py::error_already_set& e) {
      error.emplace(std::move(e));
      cancel.store(true);
    }
  };

  std::shared_ptr<app::PlannedScene> planned;
  {
    py::gil_scoped_release release;
    app::WithThreads(spec.planner.threads, [&] {
      const std::shared_ptr<const app::SceneMeshes> meshes = scene->Meshes();
      planned = std::make_shared<app::PlannedScene>(app::PlanScene(spec, *meshes, report));
    });
  }
  // the flag lives on this stack: the kept copies must not point at it
  planned->scene.planner.cancel = nullptr;
  planned->request.settings.cancel = nullptr;

  PlanOutcome out{planned, false};
  if (error) {
    // Ctrl-C: the samples done so far are the result; any other Python error is raised
    if (!error->matches(PyExc_KeyboardInterrupt)) throw std::move(*error);
    out.interrupted = true;
  }
  if (!progress.is_none() && !error)
    progress(planned->result.summary.samples, planned->result.summary.seconds);
  return out;
}

// ---- quality ----------------------------------------------------------------------------------

// Contacts from a K x 6 array (position, normal), or a sequence of Contact objects or of dicts
// {"position", "normal"[, "link"]}.
std::vector<planner::Contact> ContactsFrom(const py::handle& obj) {
  std::vector<planner::Contact> contacts;
  if (py::isinstance<py::array>(obj)) {
    const auto m = py::cast<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(obj);
    if (m.rows() > 0 && m.cols() != 6)
      throw InputError("quality: contacts: expected a K x 6 array of position and normal (was " +
                       std::to_string(m.rows()) + " x " + std::to_string(m.cols()) + ")");
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      contacts.push_back({m.row(i).head<3>().transpose(), m.row(i).tail<3>().transpose(), ""});
    return contacts;
  }
  int index = 0;
  for (const py::handle item : obj) {
    if (py::isinstance<planner::Contact>(item)) {
      contacts.push_back(item.cast<planner::Contact>());
    } else if (py::isinstance<py::dict>(item)) {
      const py::dict d = item.cast<py::dict>();
      if (!d.contains("position") || !d.contains("normal"))
        throw InputError("quality: contacts[" + std::to_string(index) +
                         "]: expected keys \"position\" and \"normal\"");
      planner::Contact c;
      c.p_W = d["position"].cast<Vector3d>();
      c.n_W = d["normal"].cast<Vector3d>();
      if (d.contains("link")) c.link = d["link"].cast<std::string>();
      contacts.push_back(c);
    } else {
      throw InputError("quality: contacts[" + std::to_string(index) +
                       "]: expected a Contact or a dict with position and normal (was " +
                       py::str(py::type::handle_of(item).attr("__name__")).cast<std::string>() + ")");
    }
    ++index;
  }
  return contacts;
}

py::dict Quality(const py::object& contacts, double mu, int edges, const Vector3d& torque_origin,
                 double torque_scale, bool reference) {
  const std::vector<planner::Contact> c = ContactsFrom(contacts);
  planner::QualityParams params;
  params.mu = mu;
  params.edges = edges;
  params.torque_origin = torque_origin;
  params.torque_scale = torque_scale;
  // as `graspsim quality`: the volume and the exact epsilon of non-closure grasps
  params.need_volume = true;
  params.exact_nonclosure_epsilon = true;
  planner::GraspQuality q;
  {
    py::gil_scoped_release release;
    q = reference ? planner::EvaluateGraspReference(c, params) : planner::EvaluateGrasp(c, params);
  }
  py::dict out;
  out["epsilon"] = q.epsilon;
  out["volume"] = q.volume;
  out["force_closure"] = q.force_closure;
  out["reason"] = q.reason;
  return out;
}

// ---- shake, colour, render --------------------------------------------------------------------

std::vector<planner::GraspResult> Shake(const ScenePtr& scene, const py::object& grasps,
                                        std::optional<int> top, std::optional<int> threads) {
  const planner::SceneSpec spec = scene->spec();  // copied with the GIL held
  std::vector<planner::GraspResult> list;
  std::optional<Isometry3d> X_WP;
  if (py::isinstance<PlanOutcome>(grasps)) {
    const PlanOutcome& r = grasps.cast<const PlanOutcome&>();
    list = r.grasps();
    X_WP = r.plan->request.X_WP;
  } else {
    list = grasps.cast<std::vector<planner::GraspResult>>();
  }
  const int n = top ? *top : spec.shake.top;
  if (n <= 0) throw InputError("shake: top must be > 0 (was " + std::to_string(n) + ")");
  std::vector<planner::GraspResult> shaken;
  {
    py::gil_scoped_release release;
    app::WithThreads(threads ? *threads : spec.planner.threads, [&] {
      const std::shared_ptr<const app::SceneMeshes> meshes = scene->Meshes();
      const hand::HandModel hand = app::SceneHand(spec);
      const int t = threads ? *threads : spec.planner.threads;
      for (int i : app::ShakeGrasps(spec, *meshes, hand, X_WP ? *X_WP : PlanPartPose(spec), list, n, t))
        shaken.push_back(list[i]);
    });
  }
  return shaken;
}

py::array_t<double> Rows3(const std::vector<Vector3d>& v) {
  py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int j = 0; j < 3; ++j) a(i, j) = v[i](j);
  return out;
}

py::dict Color(const ScenePtr& scene, const std::optional<std::string>& method,
               std::optional<int> threads) {
  std::optional<sim::FeasibilityMethod> m;
  if (method) m = sim::ParseFeasibilityMethod(*method);
  const planner::SceneSpec spec = scene->spec();  // copied with the GIL held
  app::ColorResult color;
  {
    py::gil_scoped_release release;
    app::WithThreads(threads ? *threads : spec.planner.threads, [&] {
      color = app::ColorScene(spec, *scene->Meshes(), m);
    });
  }
  py::array_t<std::int32_t> triangles({static_cast<py::ssize_t>(color.part_P.triangles.size()), py::ssize_t{3}});
  auto t = triangles.mutable_unchecked<2>();
  for (std::size_t i = 0; i < color.part_P.triangles.size(); ++i)
    for (int j = 0; j < 3; ++j) t(i, j) = color.part_P.triangles[i](j);
  py::list suggestions;
  for (const sim::ApproachSuggestion& s : color.suggestions) {
    py::dict d;
    d["point"] = s.p_P;
    d["normal"] = s.n_P;
    d["vertex"] = s.vertex;
    d["area"] = s.area;
    d["vertices"] = s.num_vertices;
    d["min_value"] = s.min_value;
    suggestions.append(d);
  }
  py::dict out;
  out["method"] = sim::FeasibilityMethodName(color.method);
  out["vertices"] = Rows3(color.part_P.vertices);
  out["triangles"] = triangles;
  out["normals"] = Rows3(color.n_P);
  out["values"] = py::array_t<double>(static_cast<py::ssize_t>(color.values.size()), color.values.data());
  out["suggestions"] = suggestions;
  return out;
}

py::array_t<std::uint8_t> ImageArray(const sim::Image& image) {
  py::array_t<std::uint8_t> out({py::ssize_t{image.height()}, py::ssize_t{image.width()}, py::ssize_t{3}});
  std::copy(image.bytes().begin(), image.bytes().end(), out.mutable_data());
  return out;
}

py::array_t<std::uint8_t> Render(const ScenePtr& scene, const std::optional<planner::GraspResult>& grasp,
                                 const std::string& view, std::optional<std::pair<int, int>> size,
                                 int supersample, std::optional<int> threads) {
  const auto [width, height] = size.value_or(std::pair<int, int>{0, 0});
  if (size && (width <= 0 || height <= 0))
    throw InputError("render: size must be (width, height) > 0 (was (" + std::to_string(width) +
                     ", " + std::to_string(height) + "))");
  const planner::SceneSpec spec = scene->spec();  // copied with the GIL held
  sim::Image image;
  {
    py::gil_scoped_release release;
    app::WithThreads(threads ? *threads : spec.planner.threads, [&] {
      const std::shared_ptr<const app::SceneMeshes> meshes = scene->Meshes();
      image = grasp ? app::RenderSceneGrasp(spec, *meshes, *grasp, view, width, height, supersample)
                    : app::RenderScene(spec, *meshes, view, width, height, supersample).image;
    });
  }
  return ImageArray(image);
}

// ---- hands ------------------------------------------------------------------------------------

py::list Hands() {
  py::list out;
  for (const std::string& name : hand::BuiltInHandNames()) {
    const hand::HandModel m = hand::BuiltInHand(name);
    int coupled = 0;
    for (const hand::Dof& d : m.dofs()) coupled += d.coupled_to >= 0 ? 1 : 0;
    py::list grips;
    for (const hand::Grip& g : m.grips()) grips.append(g.name);
    py::dict d;
    d["name"] = name;
    d["file"] = hand::BuiltInHandPath(name);
    d["dofs"] = m.num_dofs();
    d["independent_dofs"] = m.num_dofs() - coupled;
    d["joints"] = m.num_joints();
    d["bones"] = m.num_bones();
    d["grips"] = grips;
    d["default_size_m"] = py::dict(py::arg("length") = m.size().length_m,
                                   py::arg("breadth") = m.size().breadth_m);
    out.append(d);
  }
  return out;
}

py::list Grips(const std::string& name) {
  const hand::HandModel m = hand::BuiltInHand(name);
  std::vector<std::string> dof_names;
  for (const hand::Dof& d : m.dofs()) dof_names.push_back(d.name);
  py::list out;
  for (const hand::Grip& g : m.grips()) {
    py::dict d;
    d["name"] = g.name;
    d["description"] = g.description;
    d["finger_order"] = g.finger_order;
    d["gcp_position_m"] = Vector3d(g.X_HG.translation());
    d["approach"] = hand::ApproachDirection(g.X_HG);
    d["dof_names"] = dof_names;
    d["q_open"] = g.q_open;
    d["q_closed"] = g.q_closed;
    out.append(d);
  }
  return out;
}

// The fields a one-hand grasp and one hand of a pair share: sample, grip, roll and palm pose.
template <class T>
void DefPalmFields(py::class_<T>& c, const char* id_doc, const char* roll_doc) {
  c.def_readonly("id", &T::id, id_doc)
      .def_readonly("sample_seed", &T::sample_seed)
      .def_readonly("grip", &T::grip)
      .def_readonly("roll", &T::roll, roll_doc)
      .def_property_readonly("position", [](const T& g) { return g.p_WH; }, "palm position (m, world)")
      .def_property_readonly("quaternion", [](const T& g) {
            return Eigen::Vector4d(g.q_WH.w(), g.q_WH.x(), g.q_WH.y(), g.q_WH.z()); },
          "palm orientation (w, x, y, z)")
      .def_property_readonly("matrix", [](const T& g) { return Matrix(g.X_WH()); }, "palm pose X_WH as a 4 x 4 matrix");
}

std::string SideName(hand::Side side) { return side == hand::Side::kLeft ? "left" : "right"; }

std::string GraspRepr(const planner::GraspResult& g) {
  return "<graspsim.Grasp id=" + std::to_string(g.id) + " epsilon=" + py::repr(py::float_(g.epsilon)).cast<std::string>() +
         (g.usable() ? "" : " rejected: " + g.rejection) + ">";
}

}  // namespace

void Bind(py::module_& m) {
  m.doc() =
      "graspsim: user-guided grasp planning for digital human and robot hands.\n\n"
      "Each function calls the library function the graspsim CLI command calls, with the GIL\n"
      "released. Lengths are metres, angles radians, poses world frame; arrays are numpy.\n\n"
      "    import graspsim\n"
      "    scene = graspsim.load_scene('scenes/cylinder.yaml')\n"
      "    result = graspsim.plan(scene, grasps=200, seed=1)\n"
      "    result.grasps[0].epsilon, result.poses.shape   # best grasp; (200, 7)\n\n"
      "Bad input raises ValueError with the CLI's message (file:line: what was expected);\n"
      "other failures raise RuntimeError.";
  m.attr("__version__") = GRASPSIM_VERSION;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::class_<planner::Contact>(m, "Contact", "A point contact on the part surface (world frame).")
      .def(py::init([](const Vector3d& p, const Vector3d& n, const std::string& link) {
             return planner::Contact{p, n, link};
           }),
           py::arg("position"), py::arg("normal"), py::arg("link") = "")
      .def_readwrite("position", &planner::Contact::p_W, "point on the part surface (m)")
      .def_readwrite("normal", &planner::Contact::n_W, "inward unit normal of the part surface")
      .def_readwrite("link", &planner::Contact::link, "hand link that touches")
      .def("__repr__", [](const planner::Contact& c) {
        return "<graspsim.Contact " + c.link + " at " + py::repr(py::cast(c.p_W)).cast<std::string>() + ">";
      });

  py::class_<planner::ShakeOutcome>(m, "ShakeOutcome", "Outcome of the dynamic shake test of one grasp.")
      .def_readonly("passed", &planner::ShakeOutcome::passed)
      .def_readonly("slip_m", &planner::ShakeOutcome::slip_m, "largest displacement of the part relative to the palm (m)")
      .def_readonly("slip_angle_rad", &planner::ShakeOutcome::slip_angle_rad, "largest rotation of the part relative to the palm")
      .def_readonly("time_to_fall_s", &planner::ShakeOutcome::time_to_fall_s, "when it fell; None = held throughout");

  py::class_<planner::HandGrasp> hand_grasp(m, "HandGrasp",
                                            "One hand of a two-hand grasp: its own sample, final pose, joints and contacts.");
  DefPalmFields(hand_grasp, "this hand's sample index", "rotation about this hand's approach direction (rad)");
  hand_grasp
      .def_readonly("joints", &planner::HandGrasp::joints, "joint angles (rad), this hand's model order")
      .def_readonly("contacts", &planner::HandGrasp::contacts, "this hand's contacts")
      .def_readonly("epsilon_alone", &planner::HandGrasp::epsilon, "epsilon of this hand's contacts alone")
      .def_readonly("approach_distance", &planner::HandGrasp::approach_distance)
      .def_readonly("palm_gap", &planner::HandGrasp::palm_gap)
      .def("__repr__", [](const planner::HandGrasp& h) {
        return "<graspsim.HandGrasp id=" + std::to_string(h.id) + " " + h.grip + ", " +
               std::to_string(h.contacts.size()) + " contacts>";
      });

  py::class_<planner::GraspResult> grasp(m, "Grasp", "One sample of the planner: final hand pose, joints, contacts and scores.");
  DefPalmFields(grasp, "sample index", "rotation about the approach direction (rad)");
  grasp
      .def_property_readonly("pose", &PoseRow, "palm pose (x, y, z, qw, qx, qy, qz), as a row of PlanResult.poses")
      .def_readonly("joints", &planner::GraspResult::joints, "joint angles (rad), hand model order (PlanResult.dof_names)")
      .def_readonly("contacts", &planner::GraspResult::contacts, "for a two-hand grasp the union, the first hand's first")
      .def_property_readonly("hands", [](const planner::GraspResult& g) {
            return g.pair ? std::vector<planner::HandGrasp>{g.pair->first, g.pair->second}
                          : std::vector<planner::HandGrasp>{}; },
          "two-hand grasp: [first hand, second hand]; [] for a one-hand grasp")
      .def_property_readonly("second_hand", [](const planner::GraspResult& g) -> py::object {
            return g.pair ? py::cast(g.pair->second) : py::object(py::none()); },
          "two-hand grasp: the second hand's HandGrasp; None for a one-hand grasp")
      .def_property_readonly("hand_gap", [](const planner::GraspResult& g) -> py::object {
            return g.pair ? py::object(py::float_(g.pair->hand_gap)) : py::object(py::none()); },
          "two-hand grasp: smallest distance between the hands (m); None for one hand")
      .def_readonly("epsilon", &planner::GraspResult::epsilon, "epsilon quality (> 0 iff force closure)")
      .def_property_readonly("volume", [](const planner::GraspResult& g) {
            return g.volume_computed ? py::object(py::float_(g.volume)) : py::object(py::none()); },
          "6D wrench hull volume; None when not computed (plan with the scene's planner.volume)")
      .def_readonly("force_closure", &planner::GraspResult::force_closure)
      .def_property_readonly("usable", &planner::GraspResult::usable, "force closure and no obstacle collision")
      .def_readonly("rejection", &planner::GraspResult::rejection, "why the grasp is unusable; '' when usable")
      .def_readonly("approach_distance", &planner::GraspResult::approach_distance, "how far the hand moved along the approach (m)")
      .def_readonly("shake", &planner::GraspResult::shake, "ShakeOutcome when shaken, else None")
      .def_readonly("palm_gap", &planner::GraspResult::palm_gap)
      .def_readonly("group", &planner::GraspResult::group, "distinct-grasp group, 1-based (0: not grouped)")
      .def_readonly("group_size", &planner::GraspResult::group_size)
      .def_property_readonly("natural", [](const planner::GraspResult& g) -> py::object {
            if (!g.natural) return py::none();
            const planner::Naturalness& n = *g.natural;
            return py::dict(py::arg("score") = n.score, py::arg("palm") = n.palm, py::arg("wrap") = n.wrap,
                            py::arg("opposition") = n.opposition, py::arg("comfort") = n.comfort,
                            py::arg("closure") = n.closure);
          }, "human-likeness scores (usable grasps), else None")
      .def_property_readonly("task", [](const planner::GraspResult& g) -> py::object {
            if (!g.task) return py::none();
            return py::dict(py::arg("gravity_load") = g.task->gravity_load,
                            py::arg("worst_pose") = g.task->worst_pose,
                            py::arg("wrench_scale") = g.task->wrench_scale);
          }, "task qualities (where computed), else None")
      .def_property_readonly("mu", [](const planner::GraspResult& g) { return g.quality.mu; })
      .def_property_readonly("edges", [](const planner::GraspResult& g) { return g.quality.edges; })
      .def_property_readonly("torque_origin", [](const planner::GraspResult& g) { return g.quality.torque_origin; }, "p_WT (m)")
      .def_property_readonly("torque_scale", [](const planner::GraspResult& g) { return g.quality.torque_scale; }, "r (m)")
      .def("__repr__", &GraspRepr);

  py::class_<planner::PlanSummary>(m, "Summary", "Counts of a planning run.")
      .def_readonly("samples", &planner::PlanSummary::samples)
      .def_readonly("force_closure", &planner::PlanSummary::force_closure)
      .def_readonly("usable", &planner::PlanSummary::usable)
      .def_readonly("rejections", &planner::PlanSummary::rejections, "reason -> count")
      .def_readonly("best_epsilon", &planner::PlanSummary::best_epsilon)
      .def_readonly("best_volume", &planner::PlanSummary::best_volume)
      .def_readonly("seconds", &planner::PlanSummary::seconds)
      .def_property_readonly("grasps_per_second", &planner::PlanSummary::grasps_per_second)
      .def("__str__", &planner::FormatSummary);

  py::class_<PlanOutcome>(m, "PlanResult",
                          "Ranked grasps of a plan (usable first, best first) and its summary, "
                          "also as numpy arrays with one row per grasp in rank order.")
      .def_property_readonly("grasps", &PlanOutcome::grasps)
      .def_property_readonly("summary", [](const PlanOutcome& r) { return r.plan->result.summary; })
      .def_readonly("interrupted", &PlanOutcome::interrupted,
                    "True when Ctrl-C stopped the plan: the grasps are the samples done")
      .def_property_readonly("hand", [](const PlanOutcome& r) { return r.plan->hand.name(); })
      .def_property_readonly("dof_names", [](const PlanOutcome& r) {
        std::vector<std::string> v;
        for (const hand::Dof& d : r.plan->hand.dofs()) v.push_back(d.name);
        return v;
      })
      .def_property_readonly("side", [](const PlanOutcome& r) { return SideName(r.plan->hand.side()); },
                             "'left' or 'right': the (first) hand's side")
      .def_property_readonly("second_hand", [](const PlanOutcome& r) -> py::object {
        if (!r.plan->second) return py::none();
        const app::SecondHandPlan& s = r.plan->second.value();
        return py::dict(py::arg("hand") = s.hand.name(), py::arg("side") = SideName(s.hand.side()),
                        py::arg("grip") = s.request.grip, py::arg("dof_names") = s.info.second_dof_names);
      }, "two-hand plan: the second hand's name, side, grip and DOF names; None for one hand")
      .def_property_readonly("seed", [](const PlanOutcome& r) { return r.plan->request.settings.seed; })
      .def_property_readonly("threads", [](const PlanOutcome& r) { return r.plan->request.settings.threads; })
      .def_property_readonly("part_pose", [](const PlanOutcome& r) { return Matrix(r.plan->request.X_WP); },
                             "part pose X_WP of the grasps (4 x 4)")
      .def_property_readonly("approach", [](const PlanOutcome& r) {
        const planner::ApproachLine& a = r.plan->result.approach;
        return py::dict(py::arg("point") = a.p_W, py::arg("normal") = a.n_W, py::arg("direction") = a.d_W);
      }, "the resolved approach line: snapped point, outward normal, direction (world)")
      .def_property_readonly("poses", &Poses, "N x 7 palm poses (x, y, z, qw, qx, qy, qz)")
      .def_property_readonly("joints", &Joints, "N x dof joint angles (rad)")
      .def_property_readonly("ids", [](const PlanOutcome& r) { return Flags<std::int64_t>(r, [](const auto& g) { return g.id; }); })
      .def_property_readonly("epsilon", [](const PlanOutcome& r) { return Column(r, [](const auto& g) { return g.epsilon; }); })
      .def_property_readonly("volume", [](const PlanOutcome& r) {
        return Column(r, [](const auto& g) { return g.volume_computed ? g.volume : std::nan(""); });
      }, "hull volumes; NaN where not computed")
      .def_property_readonly("roll", [](const PlanOutcome& r) { return Column(r, [](const auto& g) { return g.roll; }); }, "rad")
      .def_property_readonly("group", [](const PlanOutcome& r) { return Flags<std::int64_t>(r, [](const auto& g) { return g.group; }); }, "distinct-grasp group (0: not grouped)")
      .def_property_readonly("force_closure", [](const PlanOutcome& r) { return Flags<bool>(r, [](const auto& g) { return g.force_closure; }); })
      .def_property_readonly("usable", [](const PlanOutcome& r) { return Flags<bool>(r, [](const auto& g) { return g.usable(); }); })
      .def_property_readonly("contacts", &ContactTable,
                             "every contact, one row each: dict of grasp (row index, int64), id "
                             "(int64), position (K x 3), normal (K x 3), link (list of str)")
      .def("write", [](const PlanOutcome& r, const std::string& dir, bool pictures) {
        py::gil_scoped_release release;
        if (pictures || !r.plan->scene.output.png) return app::WritePlanFiles(*r.plan, dir);
        app::PlannedScene plan = *r.plan;
        plan.scene.output.png = false;
        return app::WritePlanFiles(plan, dir);
      }, py::arg("dir"), py::arg("pictures") = true,
      "Writes grasps.json, grasps.csv (output.csv) and, with pictures and the scene's output.png,\n"
      "the pictures of the best grasps into dir, as `graspsim plan` does; returns the paths.")
      .def("__len__", [](const PlanOutcome& r) { return r.grasps().size(); })
      .def("__repr__", [](const PlanOutcome& r) {
        return "<graspsim.PlanResult " + std::to_string(r.grasps().size()) + " grasps, " +
               std::to_string(r.plan->result.summary.usable) + " usable" + (r.interrupted ? ", interrupted" : "") + ">";
      });

  py::class_<planner::PartSpec>(m, "Part", "The part of a scene.")
      .def_readonly("mesh", &planner::PartSpec::mesh, "absolute path of the mesh file")
      .def_readonly("mesh_scale", &planner::PartSpec::mesh_scale, "metres per mesh unit")
      .def_property_readonly("pose", [](const planner::PartSpec& p) { return Matrix(p.X_WP); }, "X_WP (4 x 4)")
      .def_readonly("mass", &planner::PartSpec::mass, "kg, None when unset")
      .def_readonly("center_of_mass", &planner::PartSpec::p_PCm, "part frame (m), None when unset")
      .def_readonly("friction", &planner::PartSpec::friction);

  py::class_<planner::ObstacleSpec>(m, "Obstacle", "A fixed obstacle of a scene.")
      .def_readonly("name", &planner::ObstacleSpec::name)
      .def_readonly("mesh", &planner::ObstacleSpec::mesh)
      .def_readonly("mesh_scale", &planner::ObstacleSpec::mesh_scale)
      .def_property_readonly("pose", [](const planner::ObstacleSpec& o) { return Matrix(o.X_WB); }, "X_WB (4 x 4)");

  py::class_<Scene, ScenePtr>(m, "Scene",
                              "A scene file as values (lengths in metres, angles in radians). The "
                              "planner settings, grip, approach point and quality are writable.")
      .def(py::init(&SceneFromDict), py::arg("scene"), py::arg("base_dir") = ".",
           "A scene from a dict with the keys of a scene file; relative paths resolve against base_dir.")
      .def_property_readonly("file", [](const Scene& s) { return s.spec().file; })
      .def_property_readonly("name", [](const Scene& s) { return s.spec().name; })
      .def_property_readonly("units", [](const Scene& s) { return std::string(planner::UnitName(s.spec().units)); })
      .def_property_readonly("part", [](const Scene& s) { return s.spec().part; })
      .def_property_readonly("obstacles", [](const Scene& s) { return s.spec().obstacles; })
      .def_property_readonly("assembly_path", [](const Scene& s) {
        std::vector<Eigen::Matrix4d> v;
        for (const Isometry3d& X : s.spec().assembly_path) v.push_back(X.matrix());
        return v;
      }, "part poses X_WP along the path (4 x 4 each)")
      .def_property_readonly("hand", [](const Scene& s) {
        const hand::HandChoice& h = s.spec().hand.choice;
        return py::dict(py::arg("name") = h.name, py::arg("file") = h.file,
                        py::arg("side") = SideName(h.side),
                        py::arg("length_m") = h.length_m, py::arg("breadth_m") = h.breadth_m);
      })
      .def_property("grip", [](const Scene& s) { return s.spec().grip; },
                    [](Scene& s, const std::string& g) { s.spec().grip = g; })
      .def_property("approach_point", [](const Scene& s) -> py::object {
            const auto& a = s.spec().approach;
            if (!a || a->kind != planner::ApproachSpec::Kind::kPoint) return py::none();
            return py::cast(a->p_PA);
          },
          [](Scene& s, const Vector3d& p) {
            if (!s.spec().approach) s.spec().approach = planner::ApproachSpec{};
            s.spec().approach->kind = planner::ApproachSpec::Kind::kPoint;
            s.spec().approach->p_PA = p;
          }, "approach point on the part (part frame, m); None for a suggested approach")
      .def_property("seed", [](const Scene& s) { return s.spec().planner.seed; },
                    [](Scene& s, std::uint64_t v) { s.spec().planner.seed = v; })
      .def_property("grasps", [](const Scene& s) { return s.spec().planner.grasps; },
                    [](Scene& s, std::optional<int> v) { s.spec().planner.grasps = v; }, "sample count (None: time budget)")
      .def_property("time", [](const Scene& s) { return s.spec().planner.time_s; },
                    [](Scene& s, std::optional<double> v) { s.spec().planner.time_s = v; }, "time budget (s)")
      .def_property("threads", [](const Scene& s) { return s.spec().planner.threads; },
                    [](Scene& s, int v) { s.spec().planner.threads = v; }, "worker threads (0 = all cores)")
      .def_property("mu", [](const Scene& s) { return s.spec().quality.mu; },
                    [](Scene& s, double v) { s.spec().quality.mu = v; }, "friction coefficient of the pyramids")
      .def_property("edges", [](const Scene& s) { return s.spec().quality.edges; },
                    [](Scene& s, int v) { s.spec().quality.edges = v; }, "pyramid edges per contact")
      .def_property("shake_enabled", [](const Scene& s) { return s.spec().shake.enabled; },
                    [](Scene& s, bool v) { s.spec().shake.enabled = v; }, "plan shakes its best shake_top grasps")
      .def_property("shake_top", [](const Scene& s) { return s.spec().shake.top; },
                    [](Scene& s, int v) { s.spec().shake.top = v; })
      .def("__repr__", [](const Scene& s) {
        return "<graspsim.Scene " + s.spec().name + " (" + s.spec().file + "), grip '" + s.spec().grip + "'>";
      });

  m.def("load_scene", &LoadScene, py::arg("path"),
        "Reads and validates a scene file (YAML) as `graspsim check` and `plan` do.\n\n"
        "Raises ValueError 'file:line: key: expected ... (was ...)' for any problem.");
  m.def("plan", &Plan, py::arg("scene"), py::arg("grasps") = py::none(), py::arg("time") = py::none(),
        py::arg("threads") = py::none(), py::arg("seed") = py::none(), py::arg("progress") = py::none(),
        py::arg("keep_rejected") = false,
        "Plans grasps for a scene as `graspsim plan` does (sample, approach, close, score, rank;\n"
        "shakes the best ones when the scene's shake section is enabled).\n\n"
        "The result keeps every usable grasp and, of the rejected samples, a few examples per reason\n"
        "(all are counted in summary['rejections']); keep_rejected=True keeps every sample, as\n"
        "`graspsim plan --keep-rejected` does (for analyses over all samples).\n\n"
        "grasps: number of samples, or time: budget in seconds (either replaces the scene's limits);\n"
        "threads: worker threads (0 = all cores; the grasps do not depend on it); seed: plan seed;\n"
        "progress: callable(samples_done, seconds), called at most 4 times a second and once at the end.\n\n"
        "Ctrl-C stops the plan and returns the samples done so far (result.interrupted is True).\n"
        "An exception raised by progress stops the plan and is raised. Bad input raises ValueError.");
  m.def("quality", &Quality, py::arg("contacts"), py::arg("mu") = 0.5, py::arg("edges") = 8,
        py::arg("torque_origin") = Vector3d::Zero(), py::arg("torque_scale") = 1.0, py::arg("reference") = false,
        "Scores one grasp as `graspsim quality` does: a dict of epsilon, volume, force_closure, reason.\n\n"
        "contacts: a K x 6 array (position, inward normal), or a list of Contact or of dicts with\n"
        "'position' and 'normal'; torque of force f at p: (p - torque_origin) x f / torque_scale.\n"
        "reference: the straightforward full-hull evaluation. Bad parameters raise ValueError.");
  m.def("shake", &Shake, py::arg("scene"), py::arg("grasps"), py::arg("top") = py::none(),
        py::arg("threads") = py::none(),
        "Shakes the best `top` usable grasps (default: the scene's shake.top) as `graspsim shake` does.\n\n"
        "grasps: a PlanResult or a list of Grasp in rank order. Returns the shaken grasps, each with\n"
        "its shake outcome, in rank order.");
  m.def("color", &Color, py::arg("scene"), py::arg("method") = py::none(), py::arg("threads") = py::none(),
        "Feasibility colouring of the part as `graspsim color` does; method 'psd' or 'clearance'\n"
        "(default: the scene's). Returns a dict: method, vertices (V x 3, part frame, m), triangles\n"
        "(F x 3), normals (V x 3, outward), values (V, m; NaN where no normal), suggestions (list).");
  m.def("render", &Render, py::arg("scene"), py::arg("grasp") = py::none(), py::arg("view") = "",
        py::arg("size") = py::none(), py::arg("supersample") = 0, py::arg("threads") = py::none(),
        "Draws the scene as `graspsim render` does, or one planned grasp as the plan's pictures do.\n\n"
        "view: 'approach', 'iso', 'front', 'side' or 'top' (default: the scene's); size: (width,\n"
        "height) in pixels (default: the scene's). Returns an H x W x 3 uint8 array.");
  m.def("hands", &Hands, "The built-in hands as `graspsim hands --json` lists them (list of dicts).");
  m.def("grips", &Grips, py::arg("hand") = "human",
        "A built-in hand's grips: name, description, finger_order, gcp_position_m, approach,\n"
        "dof_names, q_open and q_closed (rad).");
}

}  // namespace graspsim::python

PYBIND11_MODULE(graspsim, m) { graspsim::python::Bind(m); }
