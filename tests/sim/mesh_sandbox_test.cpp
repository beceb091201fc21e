#include "sim/mesh_sandbox.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <vector>

#include "sim/error.h"
#include "tests/sim/mesh_test_shapes.h"
#include "tests/sim/test_support.h"

namespace graspsim::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using testing::ErrorOf;

TEST(RunInSandbox, ReturnsTheChildsMeshExactly) {
  const TriangleMesh sphere = testing::UvSphere(0.1, 12, 24);
  const TriangleMesh back = RunInSandbox("s.stl", "STL", {}, [&] { return sphere; });
  EXPECT_EQ(back.vertices, sphere.vertices);
  EXPECT_EQ(back.triangles, sphere.triangles);
}

TEST(RunInSandbox, PassesTheChildsInputErrorOnUnchanged) {
  EXPECT_EQ(ErrorOf([] {
              RunInSandbox("a.obj", "OBJ", {}, []() -> TriangleMesh {
                throw InputError("a.obj:3: OBJ file: face has 2 corners");
              });
            }),
            "a.obj:3: OBJ file: face has 2 corners");
}

TEST(RunInSandbox, StopsAnImporterThatNeverEndsAtItsCpuLimit) {
  SandboxLimits limits;
  limits.cpu_seconds = 1;
  const std::string message = ErrorOf([&] {
    RunInSandbox("hang.dae", "COLLADA", limits, []() -> TriangleMesh {
      volatile unsigned long spins = 0;
      for (;;) spins = spins + 1;
    });
  });
  EXPECT_EQ(message,
            "hang.dae: the COLLADA importer ran out of time (more than 1 s of CPU time; the file "
            "is malformed or too large)");
}

TEST(RunInSandbox, TurnsACrashOfTheImporterIntoAMessage) {
  const std::string message = ErrorOf([] {
    RunInSandbox("crash.x", "X", {}, []() -> TriangleMesh {
      std::raise(SIGSEGV);
      return {};
    });
  });
  EXPECT_THAT(message, StartsWith("crash.x: the X importer crashed on this file (signal 11: "));
}

}  // namespace
}  // namespace graspsim::sim
