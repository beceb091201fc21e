// The sandbox's memory limit, in the slow suite because that is the one scripts/test runs outside
// the sanitizers: ASan's shadow memory needs terabytes of address space (no limit can be set).
#include <gtest/gtest.h>

#include <vector>

#include "sim/error.h"
#include "sim/mesh_sandbox.h"
#include "sim/sanitizers.h"
#include "tests/sim/test_support.h"

namespace graspsim::sim {
namespace {

using testing::ErrorOf;

TEST(RunInSandbox, RefusesAnImporterThatAllocatesBeyondTheMemoryLimit) {
  if (GRASPSIM_SANITIZED) GTEST_SKIP() << "no address-space limit under ASan/TSan (shadow memory)";
  SandboxLimits limits;
  limits.memory_bytes = 64u << 20;
  const std::string message = ErrorOf([&] {
    RunInSandbox("big.off", "OFF", limits, []() -> TriangleMesh {
      std::vector<char> huge(std::size_t{1} << 30, 1);  // 1 GiB, as a forged header would ask
      return TriangleMesh{{Eigen::Vector3d(huge[12345], 0, 0)}, {}};
    });
  });
  EXPECT_EQ(message,
            "big.off: the OFF importer ran out of memory (limit 64 MiB; see GRASPSIM_MEMORY_LIMIT)");
}

}  // namespace
}  // namespace graspsim::sim
