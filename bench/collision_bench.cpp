// One capsule (a finger link: radius 8 mm, half length 20 mm) near or touching a UV sphere of
// radius 5 cm with ~1k, 20k and 200k triangles: Intersects and Closest in the fast mode (exact
// kernels on an early-exit BVH walk) against the reference mode (Bullet's contactPairTest).
// Each iteration takes the next of 64 poses spread over the sphere, tangent to it.

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "sim/collision_world.h"
#include "sim/mesh_geometry.h"

namespace graspsim::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kSphereRadius = 0.05;

TriangleMesh UvSphere(double radius, int slices, int stacks) {
  TriangleMesh m;
  m.vertices.push_back({0, 0, radius});
  for (int i = 1; i < stacks; ++i) {
    const double theta = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * M_PI * j / slices;
      m.vertices.push_back(radius * Vector3d(std::sin(theta) * std::cos(phi),
                                             std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  m.vertices.push_back({0, 0, -radius});
  const int bottom = m.num_vertices() - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < slices; ++j) {
    m.triangles.push_back({bottom, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
  }
  return m;
}

// size index 0, 1, 2 -> 1024, 20000, 199712 triangles
const std::shared_ptr<const CollisionMesh>& Sphere(int size) {
  static std::map<int, std::shared_ptr<const CollisionMesh>> cache;
  auto it = cache.find(size);
  if (it == cache.end()) {
    static const std::array<std::array<int, 2>, 3> kSlicesStacks{
        {{32, 17}, {100, 101}, {316, 317}}};
    const auto& ss = kSlicesStacks.at(size);
    it = cache.emplace(size, CollisionMesh::Build(UvSphere(kSphereRadius, ss[0], ss[1]))).first;
  }
  return it->second;
}

// 64 capsule poses tangent to the sphere: the axis perpendicular to the radial direction, the
// surface at `gap` (m, negative = penetration)
std::vector<Isometry3d> TangentPoses(double radius, double gap) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Isometry3d> poses;
  for (int i = 0; i < 64; ++i) {
    const Vector3d dir = Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Vector3d axis = dir.unitOrthogonal();
    Isometry3d X = Isometry3d::Identity();
    X.linear() = sim::RotationBetween(Vector3d::UnitZ(), axis);
    X.translation() = dir * (kSphereRadius + radius + gap);
    poses.push_back(X);
  }
  return poses;
}

// args: size index, gap in micrometres (negative = touching)
void Run(benchmark::State& state, QueryMode mode, bool closest) {
  const auto& mesh = Sphere(static_cast<int>(state.range(0)));
  const double gap = state.range(1) * 1e-6;
  const Capsule capsule(0.008, 0.02);
  const auto poses = TangentPoses(capsule.radius(), gap);
  CollisionWorld world(mode);
  const int index = world.AddMesh(mesh, Isometry3d::Identity());
  size_t i = 0;
  int hits = 0;
  for (auto _ : state) {
    const Isometry3d& X_WS = poses[i++ % poses.size()];
    if (closest) {
      const auto c = world.Closest(capsule, X_WS, index, 0.005);
      hits += c.has_value() && c->distance <= 0;
      benchmark::DoNotOptimize(c);
    } else {
      const bool hit = world.Intersects(capsule, X_WS, index, 0.0);
      hits += hit;
      benchmark::DoNotOptimize(hit);
    }
  }
  state.counters["triangles"] = mesh->mesh().num_triangles();
  state.counters["hit_rate"] = static_cast<double>(hits) / std::max<size_t>(i, 1);
}

void BM_IntersectsFast(benchmark::State& s) { Run(s, QueryMode::kFast, false); }
void BM_IntersectsReference(benchmark::State& s) { Run(s, QueryMode::kReference, false); }
void BM_ClosestFast(benchmark::State& s) { Run(s, QueryMode::kFast, true); }
void BM_ClosestReference(benchmark::State& s) { Run(s, QueryMode::kReference, true); }

// touching: 0.5 mm penetration; near: 1 mm clear
void Args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"size", "gap_um"});
  for (int size = 0; size < 3; ++size) {
    for (const int gap : {-500, 1000}) b->Args({size, gap});
  }
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_IntersectsFast)->Apply(Args);
BENCHMARK(BM_IntersectsReference)->Apply(Args);
BENCHMARK(BM_ClosestFast)->Apply(Args);
BENCHMARK(BM_ClosestReference)->Apply(Args);

// Google Benchmark's console output, then a table of fast against reference CPU times per query
class SideBySideReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration && !run.error_occurred) {
        cpu_us_[run.benchmark_name()] = run.GetAdjustedCPUTime();  // all in microseconds
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-12s %-24s %12s %14s %9s\n", "query", "case", "fast (us)", "reference (us)",
                "speed-up");
    for (const auto& [name, fast] : cpu_us_) {
      const auto at = name.find("Fast/");
      if (at == std::string::npos) continue;
      const std::string reference_name = name.substr(0, at) + "Reference/" + name.substr(at + 5);
      const auto it = cpu_us_.find(reference_name);
      if (it == cpu_us_.end()) continue;
      std::printf("%-12s %-24s %12.2f %14.2f %8.0fx\n", name.substr(3, at - 3).c_str(),
                  name.substr(at + 5).c_str(), fast, it->second, it->second / fast);
    }
  }

 private:
  std::map<std::string, double> cpu_us_;
};

}  // namespace
}  // namespace graspsim::sim

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  graspsim::sim::SideBySideReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
