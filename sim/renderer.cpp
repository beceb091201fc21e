#include "sim/renderer.h"

// OSMesa exports the GL 2+ entry points itself; no loader is needed.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <variant>

#include "sim/error.h"
#include "sim/mesh_geometry.h"
#include "sim/sanitizers.h"
#include "sim/shape_tessellation.h"

// Mesa's OSMesa (22.3) never frees the framebuffer it makes on OSMesaMakeCurrent (about 200
// bytes per context, also after OSMesaDestroyContext); keep LeakSanitizer runs about our code.
#if GRASPSIM_UNDER_ASAN
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

namespace graspsim::sim {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::Vector3i;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCreaseCos = 0.766;  // cos 40 degrees: sharper edges stay sharp when smooth
const Colour kOutline{0.18f, 0.19f, 0.21f};

// Vertex and fragment shader (GLSL 1.20, compatibility profile): per-pixel lighting in eye
// space with a key light (upper left), a fill light (right), and a sky/ground ambient, in
// linear light. A surface facing the camera receives 1.0 in total, so it shows its own colour.
constexpr const char* kVertexShader = R"(#version 120
varying vec3 v_position;
varying vec3 v_normal;
varying vec4 v_colour;
void main() {
  v_position = gl_Vertex.xyz;
  v_normal = gl_Normal;
  v_colour = gl_Color;
  gl_Position = gl_ProjectionMatrix * gl_Vertex;
}
)";

constexpr const char* kFragmentShader = R"(#version 120
varying vec3 v_position;
varying vec3 v_normal;
varying vec4 v_colour;
void main() {
  vec3 n = v_normal;
  if (dot(n, n) < 1e-12) n = cross(dFdx(v_position), dFdy(v_position));
  n = normalize(n);
  vec3 v = normalize(-v_position);
  if (dot(n, v) < 0.0) n = -n;  // two-sided: inconsistent windings still face the viewer
  vec3 key = normalize(vec3(-0.45, 0.55, 0.70));
  vec3 fill = normalize(vec3(0.60, -0.25, 0.75));
  vec3 ambient = mix(vec3(0.15), vec3(0.27), 0.5 + 0.5 * n.y);
  vec3 albedo = pow(v_colour.rgb, vec3(2.2));
  vec3 light = ambient + 0.80 * max(dot(n, key), 0.0) + 0.30 * max(dot(n, fill), 0.0);
  vec3 h = normalize(key + v);
  vec3 linear = albedo * light + vec3(0.16) * pow(max(dot(n, h), 0.0), 48.0);
  gl_FragColor = vec4(pow(clamp(linear, 0.0, 1.0), vec3(1.0 / 2.2)), v_colour.a);
}
)";

// Triangles ready for GL: eye-space positions and normals, RGBA colours, three per triangle.
struct Batch {
  std::vector<float> positions;
  std::vector<float> normals;
  std::vector<float> colours;
  std::vector<float> lines;  // outline segments, two points each
  float opacity = 1.0f;
  double depth = 0;  // distance of the batch centre from the eye, for back-to-front order
  // markers (spheres, cones) show over kUnder meshes: see Renderer::Render
  enum Kind { kPlain, kUnder, kMarker } kind = kPlain;

  int num_vertices() const { return static_cast<int>(positions.size() / 3); }
};

// Id per vertex such that vertices at exactly the same position share one (STL-like meshes
// repeat every vertex per triangle); *count receives the number of distinct ids.
std::vector<int> Weld(const TriangleMesh& mesh, int* count) {
  const int nv = mesh.num_vertices();
  std::vector<int> order(nv);
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&mesh](int a, int b) {
    const Vector3d &p = mesh.vertices[a], &q = mesh.vertices[b];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> weld(nv);
  int ids = 0;
  for (int k = 0; k < nv; ++k) {
    if (k > 0 && less(order[k - 1], order[k])) ++ids;
    weld[order[k]] = ids;
  }
  *count = nv == 0 ? 0 : ids + 1;
  return weld;
}

// Per-corner normals (three per triangle): flat = the triangle's own; smooth = area-weighted
// mean over the triangles around the corner's position (vertices welded by exact position)
// whose normals lie within the crease angle of this triangle's.
std::vector<Vector3d> CornerNormals(const TriangleMesh& mesh, Shading shading) {
  const int nt = mesh.num_triangles();
  std::vector<Vector3d> area(nt), unit(nt);
  for (int t = 0; t < nt; ++t) {
    area[t] = TriangleAreaVector(mesh, t);
    const double a = area[t].norm();
    unit[t] = a > 0 ? Vector3d(area[t] / a) : Vector3d::Zero();
  }
  std::vector<Vector3d> corner(3 * static_cast<std::size_t>(nt));
  if (shading == Shading::kFlat) {
    for (int t = 0; t < nt; ++t) corner[3 * t] = corner[3 * t + 1] = corner[3 * t + 2] = unit[t];
    return corner;
  }
  int ids = 0;
  const std::vector<int> weld = Weld(mesh, &ids);
  // triangles around each welded vertex (compressed rows)
  std::vector<int> start(ids + 1, 0);
  for (const Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++start[weld[t[k]] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> around(start.back()), fill(start.begin(), start.end() - 1);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) around[fill[weld[mesh.triangles[t][k]]]++] = t;
  }
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int w = weld[mesh.triangles[t][k]];
      Vector3d n = Vector3d::Zero();
      for (int i = start[w]; i < start[w + 1]; ++i) {
        const int u = around[i];
        if (unit[t].dot(unit[u]) >= kCreaseCos) n += area[u];
      }
      const double len = n.norm();
      corner[3 * t + k] = len > 0 ? Vector3d(n / len) : unit[t];
    }
  }
  return corner;
}

// Outline of a mesh seen from eye point e_M (mesh frame) as line segments in frame C: boundary
// and non-manifold edges, creases sharper than the smooth-shading angle, and silhouettes (edges
// between a triangle facing the eye and one facing away). Windings may be inconsistent: a
// neighbour whose shared edge runs the same way is compared with its normal flipped.
std::vector<float> OutlineSegments(const TriangleMesh& mesh, const Isometry3d& X_CM,
                                   bool creases) {
  const int nt = mesh.num_triangles();
  const Vector3d e_M = X_CM.inverse().translation();
  std::vector<Vector3d> unit(nt);
  std::vector<bool> facing(nt);
  for (int t = 0; t < nt; ++t) {
    const Vector3d a = TriangleAreaVector(mesh, t);
    const double len = a.norm();
    unit[t] = len > 0 ? Vector3d(a / len) : Vector3d::Zero();
    facing[t] = unit[t].dot(e_M - mesh.vertices[mesh.triangles[t][0]]) > 0;
  }
  int ids = 0;
  const std::vector<int> weld = Weld(mesh, &ids);
  // every edge as (low id, high id, triangle, runs low to high), sorted to group neighbours
  struct Edge {
    int lo, hi, t;
    bool forward;
    int corner;  // vertex index of the edge's low end, for its position
    int other;   // vertex index of the high end
  };
  std::vector<Edge> edges;
  edges.reserve(3 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    if (unit[t].isZero()) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      const int wa = weld[a], wb = weld[b];
      if (wa == wb) continue;
      edges.push_back(wa < wb ? Edge{wa, wb, t, true, a, b} : Edge{wb, wa, t, false, b, a});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.lo, x.hi, x.t) < std::tie(y.lo, y.hi, y.t);
  });
  std::vector<float> segments;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    bool draw = j - i != 2;  // boundary or non-manifold
    if (!draw) {
      const Edge &x = edges[i], &y = edges[i + 1];
      const double sign = x.forward == y.forward ? -1.0 : 1.0;  // same direction: inconsistent
      const bool facing_y = sign > 0 ? facing[y.t] : !facing[y.t];
      draw = (creases && sign * unit[x.t].dot(unit[y.t]) < kCreaseCos) || facing[x.t] != facing_y;
    }
    if (draw) {
      for (int v : {edges[i].corner, edges[i].other}) {
        const Vector3d p_C = X_CM * mesh.vertices[v];
        segments.insert(segments.end(), {float(p_C.x()), float(p_C.y()), float(p_C.z())});
      }
    }
    i = j;
  }
  return segments;
}

// World-to-camera transform of a look-at camera (camera looks down its -z, y up).
Isometry3d CameraFromWorld(const Camera& camera) {
  const Vector3d forward = camera.target - camera.eye;
  if (!(forward.norm() > 0) || !camera.eye.allFinite() || !camera.target.allFinite()) {
    throw InputError("camera eye and target should be distinct finite points (were eye " +
                     [&] {
                       std::ostringstream s;
                       s << camera.eye.transpose() << ", target " << camera.target.transpose();
                       return s.str();
                     }() +
                     ")");
  }
  const Vector3d f = forward.normalized();
  Vector3d up = camera.up - camera.up.dot(f) * f;
  if (up.norm() < 1e-9) up = Vector3d::UnitY() - Vector3d::UnitY().dot(f) * f;
  if (up.norm() < 1e-9) up = Vector3d::UnitZ() - Vector3d::UnitZ().dot(f) * f;
  const Vector3d u = up.normalized();
  const Vector3d s = f.cross(u);
  Matrix3d R_CW;
  R_CW.row(0) = s.transpose();
  R_CW.row(1) = u.transpose();
  R_CW.row(2) = -f.transpose();
  Isometry3d X_CW = Isometry3d::Identity();
  X_CW.linear() = R_CW;
  X_CW.translation() = -R_CW * camera.eye;
  return X_CW;
}

Matrix4d Perspective(double fov_y_deg, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(fov_y_deg * kPi / 360.0);
  Matrix4d P = Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far + near) / (near - far);
  P(2, 3) = 2 * far * near / (near - far);
  P(3, 2) = -1;
  return P;
}

// Appends a mesh at X_WM (with one colour or per-vertex colours) to a batch in camera frame C.
void AddMesh(Batch& batch, const TriangleMesh& mesh, const Isometry3d& X_CM, Shading shading,
             const Colour& colour, const std::vector<Colour>* vertex_colours) {
  const std::vector<Vector3d> normals = CornerNormals(mesh, shading);
  const Matrix3d R_CM = X_CM.linear();
  const float alpha = batch.opacity;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      const Vector3d p_C = X_CM * mesh.vertices[v];
      const Vector3d n_C = R_CM * normals[3 * t + k];
      const Colour& c = vertex_colours ? (*vertex_colours)[v] : colour;
      batch.positions.insert(batch.positions.end(),
                             {float(p_C.x()), float(p_C.y()), float(p_C.z())});
      batch.normals.insert(batch.normals.end(), {float(n_C.x()), float(n_C.y()), float(n_C.z())});
      batch.colours.insert(batch.colours.end(), {c.x(), c.y(), c.z(), alpha});
    }
  }
}

// Rotation taking +z onto the direction d (non-zero).
Isometry3d AlongZ(const Vector3d& origin, const Vector3d& d) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = RotationBetween(Vector3d::UnitZ(), d.normalized());
  X.translation() = origin;
  return X;
}

void CheckOpacity(float opacity, const std::string& what) {
  if (!(opacity > 0 && opacity <= 1)) {
    std::ostringstream s;
    s << what << " opacity should be in (0, 1] (was " << opacity << ")";
    throw InputError(s.str());
  }
}

void CheckDirection(const Vector3d& d, const std::string& what) {
  if (!(d.allFinite() && d.norm() > 0)) {
    std::ostringstream s;
    s << what << " should be a non-zero finite vector (was " << d.transpose() << ")";
    throw InputError(s.str());
  }
}

void CheckMesh(const RenderMesh& item, std::size_t i) {
  const std::string name = "render mesh " + std::to_string(i);
  const int nv = item.mesh.num_vertices();
  for (int t = 0; t < item.mesh.num_triangles(); ++t) {
    const Vector3i& tri = item.mesh.triangles[t];
    if ((tri.array() < 0).any() || (tri.array() >= nv).any()) {
      std::ostringstream s;
      s << name << ": triangle " << t << " has a vertex index out of range (was "
        << tri.transpose() << ", expected 0 to " << nv - 1 << ")";
      throw InputError(s.str());
    }
  }
  if (!item.vertex_colours.empty() && static_cast<int>(item.vertex_colours.size()) != nv) {
    std::ostringstream s;
    s << name << ": needs one colour per vertex (was " << item.vertex_colours.size()
      << " colours for " << nv << " vertices)";
    throw InputError(s.str());
  }
  CheckOpacity(item.opacity, name);
}

// Every item of the scene as batches in camera frame C.
std::vector<Batch> BuildBatches(const RenderScene& scene, const Isometry3d& X_CW) {
  std::vector<Batch> batches;
  const auto add = [&](const TriangleMesh& mesh, const Isometry3d& X_WM, Shading shading,
                       const Colour& colour, const std::vector<Colour>* vertex_colours,
                       float opacity, bool outline, Batch::Kind kind = Batch::kPlain,
                       bool creases = true) {
    Batch batch;
    batch.opacity = opacity;
    batch.kind = kind;
    const Isometry3d X_CM = X_CW * X_WM;
    AddMesh(batch, mesh, X_CM, shading, colour, vertex_colours);
    if (outline) batch.lines = OutlineSegments(mesh, X_CM, creases);
    if (!mesh.vertices.empty()) {
      const Aabb box = Bounds(mesh);
      batch.depth = (X_CM * box.center()).norm();
    }
    batches.push_back(std::move(batch));
  };
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const RenderMesh& item = scene.meshes[i];
    CheckMesh(item, i);
    add(item.mesh, item.X_WM, item.shading, item.colour,
        item.vertex_colours.empty() ? nullptr : &item.vertex_colours, item.opacity, item.outline,
        item.markers_over && item.opacity >= 1 ? Batch::kUnder : Batch::kPlain,
        item.outline_creases);
  }
  for (const RenderCapsule& item : scene.capsules) {
    CheckOpacity(item.opacity, "render capsule");
    add(TessellateCapsule(item.capsule), item.X_WS, Shading::kSmooth, item.colour, nullptr,
        item.opacity, true);
  }
  for (const RenderRss& item : scene.rsses) {
    CheckOpacity(item.opacity, "render RSS");
    add(TessellateRss(item.rss), item.X_WS, Shading::kSmooth, item.colour, nullptr, item.opacity,
        true);
  }
  for (const RenderSphere& item : scene.spheres) {
    Isometry3d X_WS = Isometry3d::Identity();
    X_WS.translation() = item.p_W;
    add(TessellateSphere(item.radius), X_WS, Shading::kSmooth, item.colour, nullptr, 1.0f, false,
        Batch::kMarker);
  }
  for (const RenderCone& item : scene.cones) {
    CheckDirection(item.axis_W, "render cone axis");
    CheckOpacity(item.opacity, "render cone");
    add(TessellateCone(item.half_angle, item.height), AlongZ(item.p_W, item.axis_W),
        Shading::kSmooth, item.colour, nullptr, item.opacity, false, Batch::kMarker);
  }
  for (const RenderArrow& item : scene.arrows) {
    CheckDirection(item.direction_W, "render arrow direction");
    const double radius = item.radius > 0 ? item.radius : item.length / 40;
    const Vector3d d = item.direction_W.normalized();
    add(TessellateArrow(item.length, radius), AlongZ(item.p_W - item.length * d, d),
        Shading::kSmooth, item.colour, nullptr, 1.0f, false);
  }
  return batches;
}

// Sorts the triangles of a see-through batch from far to near (stable, so deterministic).
void SortBackToFront(Batch& batch) {
  const int n = batch.num_vertices() / 3;
  std::vector<float> depth(n);
  for (int t = 0; t < n; ++t) {
    depth[t] = batch.positions[9 * t + 2] + batch.positions[9 * t + 5] + batch.positions[9 * t + 8];
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // camera looks down -z: more negative z is farther
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  Batch sorted;
  sorted.opacity = batch.opacity;
  sorted.depth = batch.depth;
  for (int t : order) {
    sorted.positions.insert(sorted.positions.end(), batch.positions.begin() + 9 * t,
                            batch.positions.begin() + 9 * t + 9);
    sorted.normals.insert(sorted.normals.end(), batch.normals.begin() + 9 * t,
                          batch.normals.begin() + 9 * t + 9);
    sorted.colours.insert(sorted.colours.end(), batch.colours.begin() + 12 * t,
                          batch.colours.begin() + 12 * t + 12);
  }
  batch = std::move(sorted);
}

GLuint CompileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("renderer: shader does not compile: ") + log);
  }
  return shader;
}

void DrawBatch(const Batch& batch) {
  if (batch.num_vertices() == 0) return;
  glVertexPointer(3, GL_FLOAT, 0, batch.positions.data());
  glNormalPointer(GL_FLOAT, 0, batch.normals.data());
  glColorPointer(4, GL_FLOAT, 0, batch.colours.data());
  glDrawArrays(GL_TRIANGLES, 0, batch.num_vertices());
}

}  // namespace

void AddShape(RenderScene& scene, const ConvexShape& shape, const Isometry3d& X_WS,
              const Colour& colour, float opacity) {
  if (const auto* capsule = std::get_if<Capsule>(&shape)) {
    scene.capsules.push_back({*capsule, X_WS, colour, opacity});
  } else {
    scene.rsses.push_back({std::get<Rss>(shape), X_WS, colour, opacity});
  }
}

RenderCone FrictionCone(const Vector3d& p_W, const Vector3d& n_W, double mu, double height,
                        const Colour& colour) {
  if (!(std::isfinite(mu) && mu >= 0)) {
    std::ostringstream s;
    s << "friction coefficient should be >= 0 (was " << mu << ")";
    throw InputError(s.str());
  }
  CheckDirection(n_W, "contact normal");
  return RenderCone{p_W, -n_W.normalized(), std::atan(mu), height, colour, 0.55f};
}

View ParseView(const std::string& name) {
  if (name == "approach") return View::kApproach;
  if (name == "iso") return View::kIso;
  if (name == "front") return View::kFront;
  if (name == "side") return View::kSide;
  if (name == "top") return View::kTop;
  throw InputError("unknown view (was \"" + name +
                   "\", expected approach, iso, front, side or top)");
}

std::string ViewName(View view) {
  switch (view) {
    case View::kApproach: return "approach";
    case View::kIso: return "iso";
    case View::kFront: return "front";
    case View::kSide: return "side";
    case View::kTop: return "top";
  }
  return "iso";
}

Vector3d ViewDirection(View view, const Vector3d& approach_W) {
  switch (view) {
    case View::kApproach: {
      CheckDirection(approach_W, "approach direction");
      // turned towards the iso eye (or world up) so the arrow and the depth of the part show
      const Vector3d a = approach_W.normalized();
      const Vector3d iso_eye = Vector3d(1, -1, 1).normalized();
      Vector3d away = iso_eye - iso_eye.dot(a) * a;
      if (away.norm() < 1e-6) away = Vector3d::UnitZ() - a.z() * a;
      if (away.norm() < 1e-6) away = Vector3d::UnitY() - a.y() * a;
      const double turn = kApproachViewTurnDeg * kPi / 180;
      return (std::cos(turn) * a - std::sin(turn) * away.normalized()).normalized();
    }
    case View::kIso: return Vector3d(-1, 1, -1).normalized();
    case View::kFront: return Vector3d::UnitY();
    case View::kSide: return -Vector3d::UnitX();
    case View::kTop: return -Vector3d::UnitZ();
  }
  return Vector3d(-1, 1, -1).normalized();
}

Camera FramePoints(const std::vector<Vector3d>& p_W, const Vector3d& view_dir_W, double aspect,
                   double fov_y_deg, double margin) {
  CheckDirection(view_dir_W, "view direction");
  if (!(aspect > 0 && std::isfinite(aspect) && fov_y_deg > 1 && fov_y_deg < 170 &&
        margin >= 0 && margin < 0.45)) {
    std::ostringstream s;
    s << "camera framing needs aspect > 0, field of view in (1, 170) degrees and margin in "
         "[0, 0.45) (were "
      << aspect << ", " << fov_y_deg << " and " << margin << ")";
    throw InputError(s.str());
  }
  const Vector3d d = view_dir_W.normalized();
  const Vector3d up_hint = std::abs(d.z()) > 0.99 ? Vector3d::UnitY() : Vector3d::UnitZ();
  const Vector3d right = d.cross(up_hint).normalized();
  const Vector3d up = right.cross(d);

  Aabb box;
  for (const Vector3d& p : p_W) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  const Vector3d centre = box.valid() ? box.center() : Vector3d::Zero();
  const double size = box.valid() ? std::max(box.extent().norm(), 1e-6) : 1.0;
  // tangents of the half angles the points may fill, after the margin on each side
  const double ty = std::tan(fov_y_deg * kPi / 360.0) * (1 - 2 * margin);
  const double tx = ty * aspect;

  // distance D along -d from the (shifted) centre that fits every point; then centre the
  // projected extent and fit again
  double shift_x = 0, shift_y = 0, distance = size;
  for (int pass = 0; pass < 3; ++pass) {
    distance = 0;
    for (const Vector3d& p : p_W) {
      const Vector3d q = p - centre;
      const double x = q.dot(right) - shift_x, y = q.dot(up) - shift_y, z = q.dot(d);
      distance = std::max({distance, std::abs(x) / tx - z, std::abs(y) / ty - z});
    }
    distance = std::max(distance, 0.5 * size);
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    for (const Vector3d& p : p_W) {
      const Vector3d q = p - centre;
      const double depth = distance + q.dot(d);
      if (depth <= 0) continue;
      const double x = (q.dot(right) - shift_x) / depth, y = (q.dot(up) - shift_y) / depth;
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
      lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
    if (lo_x > hi_x) break;
    shift_x += 0.5 * (lo_x + hi_x) * distance;
    shift_y += 0.5 * (lo_y + hi_y) * distance;
  }
  Camera camera;
  camera.target = centre + shift_x * right + shift_y * up;
  camera.eye = camera.target - distance * d;
  camera.up = up;
  camera.fov_y_deg = fov_y_deg;
  return camera;
}

std::vector<Vector3d> FramingPoints(const RenderScene& scene) {
  std::vector<Vector3d> points;
  const auto box = [&points](const Isometry3d& X_WS, const Vector3d& half) {
    for (int k = 0; k < 8; ++k) {
      const Vector3d corner((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(),
                            (k & 4 ? 1 : -1) * half.z());
      points.push_back(X_WS * corner);
    }
  };
  for (const RenderMesh& item : scene.meshes) {
    for (const Vector3d& p : item.mesh.vertices) points.push_back(item.X_WM * p);
  }
  for (const RenderCapsule& item : scene.capsules) {
    const double r = item.capsule.radius();
    box(item.X_WS, Vector3d(r, r, item.capsule.half_length() + r));
  }
  for (const RenderRss& item : scene.rsses) {
    const double r = item.rss.radius();
    box(item.X_WS, Vector3d(item.rss.half_x() + r, item.rss.half_y() + r, r));
  }
  for (const RenderSphere& item : scene.spheres) {
    Isometry3d X = Isometry3d::Identity();
    X.translation() = item.p_W;
    box(X, Vector3d::Constant(item.radius));
  }
  for (const RenderCone& item : scene.cones) {
    if (!(item.axis_W.norm() > 0)) continue;
    const double rim = item.height * std::tan(std::clamp(item.half_angle, 0.0, 1.5));
    Isometry3d X = AlongZ(item.p_W, item.axis_W);
    points.push_back(item.p_W);
    for (int k = 0; k < 8; ++k) {
      const double phi = 2 * kPi * k / 8;
      points.push_back(X * Vector3d(rim * std::cos(phi), rim * std::sin(phi), item.height));
    }
  }
  for (const RenderArrow& item : scene.arrows) {
    if (!(item.direction_W.norm() > 0)) continue;
    const Vector3d d = item.direction_W.normalized();
    const double r = 2.5 * (item.radius > 0 ? item.radius : item.length / 40);
    Isometry3d X = AlongZ(item.p_W - item.length * d, d);
    X.translation() += 0.5 * item.length * d;
    box(X, Vector3d(r, r, 0.5 * item.length));
  }
  return points;
}

Camera FrameScene(const RenderScene& scene, View view, double aspect, const Vector3d& approach_W) {
  return FramePoints(FramingPoints(scene), ViewDirection(view, approach_W), aspect);
}

struct Renderer::Impl {
  int width = 0;
  int height = 0;
  int supersample = 1;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA of the supersampled frame, bottom row first
  GLuint program = 0;

  ~Impl() {
    if (context != nullptr) OSMesaDestroyContext(context);
  }
  int full_width() const { return width * supersample; }
  int full_height() const { return height * supersample; }

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, full_width(),
                           full_height())) {
      throw std::runtime_error("renderer: cannot make the OSMesa context current");
    }
  }
};

Renderer::Renderer(int width, int height, int supersample) : impl_(std::make_unique<Impl>()) {
  constexpr int kMaxSide = 16384;
  if (width <= 0 || height <= 0 || supersample < 1 || supersample > 4 ||
      width * supersample > kMaxSide || height * supersample > kMaxSide) {
    std::ostringstream s;
    s << "renderer size should be positive with supersample 1 to 4 and at most " << kMaxSide
      << " samples a side (was " << width << " x " << height << " at supersample " << supersample
      << ")";
    throw InputError(s.str());
  }
  impl_->width = width;
  impl_->height = height;
  impl_->supersample = supersample;
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl_->context == nullptr) {
    throw std::runtime_error("renderer: cannot create an OSMesa context");
  }
  impl_->buffer.assign(4 * static_cast<std::size_t>(impl_->full_width()) * impl_->full_height(),
                       0);
  impl_->MakeCurrent();
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  impl_->program = glCreateProgram();
  glAttachShader(impl_->program, vs);
  glAttachShader(impl_->program, fs);
  glLinkProgram(impl_->program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(impl_->program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(impl_->program, sizeof(log) - 1, nullptr, log);
    throw std::runtime_error(std::string("renderer: shaders do not link: ") + log);
  }
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }
int Renderer::supersample() const { return impl_->supersample; }
double Renderer::aspect() const { return double(impl_->width) / impl_->height; }

Image Renderer::Render(const RenderScene& scene, const Camera& camera) {
  if (!(camera.fov_y_deg > 1 && camera.fov_y_deg < 170)) {
    std::ostringstream s;
    s << "camera field of view should be in (1, 170) degrees (was " << camera.fov_y_deg << ")";
    throw InputError(s.str());
  }
  const Isometry3d X_CW = CameraFromWorld(camera);
  std::vector<Batch> batches = BuildBatches(scene, X_CW);

  // near and far planes from the depth range of everything drawn
  double nearest = 1e300, farthest = 0;
  for (const Vector3d& p_W : FramingPoints(scene)) {
    const double depth = -(X_CW * p_W).z();
    nearest = std::min(nearest, depth);
    farthest = std::max(farthest, depth);
  }
  if (!(farthest > 0)) farthest = 1;
  const double far_plane = 1.05 * farthest;
  const double near_plane = std::max(0.9 * nearest, 1e-4 * far_plane);

  impl_->MakeCurrent();
  const int W = impl_->full_width(), H = impl_->full_height();
  glViewport(0, 0, W, H);
  glDisable(GL_DITHER);
  glClearColor(0, 0, 0, 1);
  glClearDepth(1.0);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

  // background gradient, top to bottom, behind everything
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_BLEND);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glShadeModel(GL_SMOOTH);
  const Colour& top = scene.background_top;
  const Colour& bottom = scene.background_bottom;
  glBegin(GL_TRIANGLE_STRIP);
  glColor3f(bottom.x(), bottom.y(), bottom.z());
  glVertex2f(-1, -1);
  glVertex2f(1, -1);
  glColor3f(top.x(), top.y(), top.z());
  glVertex2f(-1, 1);
  glVertex2f(1, 1);
  glEnd();

  // the scene: opaque first, then see-through batches from far to near without depth writes
  glMatrixMode(GL_PROJECTION);
  const Matrix4d P = Perspective(camera.fov_y_deg, aspect(), near_plane, far_plane);
  glLoadMatrixd(P.data());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glUseProgram(impl_->program);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glDepthMask(GL_TRUE);
  // markers show over kUnder meshes only when the scene has both; otherwise every batch is
  // drawn alike (opaque, outlines, see-through)
  bool under = false, markers = false;
  for (const Batch& batch : batches) {
    under = under || batch.kind == Batch::kUnder;
    markers = markers || batch.kind == Batch::kMarker;
  }
  const bool over = under && markers;
  const auto kinds = [over](std::vector<Batch::Kind> if_over) {
    return [over, if_over = std::move(if_over)](const Batch& b) {
      return !over || std::find(if_over.begin(), if_over.end(), b.kind) != if_over.end();
    };
  };
  // surfaces sit slightly behind their outlines so the lines win the depth test
  const auto draw_opaque = [&](const auto& which) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    for (const Batch& batch : batches)
      if (batch.opacity >= 1 && which(batch)) DrawBatch(batch);
    glDisable(GL_POLYGON_OFFSET_FILL);
  };
  const auto draw_see_through = [&](const auto& which) {
    std::vector<Batch*> see_through;
    for (Batch& batch : batches)
      if (batch.opacity < 1 && which(batch)) see_through.push_back(&batch);
    std::stable_sort(see_through.begin(), see_through.end(),
                     [](const Batch* a, const Batch* b) { return a->depth > b->depth; });
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (Batch* batch : see_through) {
      SortBackToFront(*batch);
      DrawBatch(*batch);
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  };
  draw_opaque(kinds({Batch::kPlain}));
  if (over) {
    // the pixels where an under mesh is in front get stencil 1
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    draw_opaque(kinds({Batch::kUnder}));
    glDisable(GL_STENCIL_TEST);
  }
  // outlines of opaque items: about one output pixel wide, dark grey
  glUseProgram(0);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
  glLineWidth(static_cast<float>(impl_->supersample));
  glDepthFunc(GL_LEQUAL);
  glColor4f(kOutline.x(), kOutline.y(), kOutline.z(), 1.0f);
  for (const Batch& batch : batches) {
    if (batch.opacity < 1 || batch.lines.empty()) continue;
    glVertexPointer(3, GL_FLOAT, 0, batch.lines.data());
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(batch.lines.size() / 3));
  }
  glDepthFunc(GL_LESS);
  glEnableClientState(GL_NORMAL_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glUseProgram(impl_->program);
  draw_see_through(kinds({Batch::kPlain, Batch::kUnder}));
  if (over) {
    // under the under meshes, the depth of the other opaque meshes alone: far, then theirs
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthFunc(GL_ALWAYS);
    glUseProgram(0);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
    glDepthRange(1.0, 1.0);
    glBegin(GL_TRIANGLE_STRIP);
    glVertex2f(-1, -1);
    glVertex2f(1, -1);
    glVertex2f(-1, 1);
    glVertex2f(1, 1);
    glEnd();
    glDepthRange(0.0, 1.0);
    glLoadMatrixd(P.data());
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glUseProgram(impl_->program);
    glDepthFunc(GL_LESS);
    draw_opaque([](const Batch& b) { return b.kind == Batch::kPlain; });
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_STENCIL_TEST);
    // the markers, hidden only by the other meshes
    draw_opaque(kinds({Batch::kMarker}));
    draw_see_through(kinds({Batch::kMarker}));
  }
  glDepthMask(GL_TRUE);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
  glUseProgram(0);
  glFinish();

  // box filter: average each s x s block; GL rows run bottom-up, image rows top-down
  const int s = impl_->supersample;
  Image image(impl_->width, impl_->height);
  std::vector<std::uint8_t>& out = image.bytes();
  const unsigned char* in = impl_->buffer.data();
  const int n = s * s;
  for (int y = 0; y < impl_->height; ++y) {
    for (int x = 0; x < impl_->width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < s; ++dy) {
        const int row = H - 1 - (y * s + dy);
        const unsigned char* p = in + 4 * (static_cast<std::size_t>(row) * W + x * s);
        for (int dx = 0; dx < s; ++dx, p += 4) {
          sum[0] += p[0];
          sum[1] += p[1];
          sum[2] += p[2];
        }
      }
      const std::size_t o = 3 * (static_cast<std::size_t>(y) * impl_->width + x);
      for (int c = 0; c < 3; ++c) out[o + c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return image;
}

}  // namespace graspsim::sim
