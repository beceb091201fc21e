// Agreement of planner/quality.h with the qhull command-line program (Debian qhull-bin): the same
// 6D wrenches go to `qhull Qt n FS`, whose facet normals/offsets and total volume are parsed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>

#include "planner/quality/quality.h"
#include "tests/planner/quality/random_contacts.h"

namespace graspsim::planner {
namespace {

struct CliHull {
  double epsilon = std::numeric_limits<double>::infinity();
  double volume = 0.0;
  int num_facets = 0;
};

bool HaveQhull() { return std::system("command -v qhull > /dev/null 2>&1") == 0; }

// Runs `qhull Qt n FS` on the points; output: "7", #facets, one line "n1..n6 offset" per facet,
// then FS: "0" and "2 area volume".
CliHull RunQhullCli(const std::vector<Wrench>& wrenches) {
  static int counter = 0;
  const std::filesystem::path input = std::filesystem::temp_directory_path() /
                                      ("graspsim_quality_qhull_" + std::to_string(getpid()) + "_" +
                                       std::to_string(counter++) + ".txt");
  {
    std::ofstream out(input);
    out.precision(17);
    out << "6\n" << wrenches.size() << "\n";
    for (const Wrench& w : wrenches) {
      for (int k = 0; k < 6; ++k) out << w[k] << (k < 5 ? " " : "\n");
    }
  }
  const std::string command = "qhull Qt n FS < '" + input.string() + "' 2>/dev/null";
  std::string text;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) text.append(buffer, n);
    pclose(pipe);
  }
  std::filesystem::remove(input);
  std::istringstream in(text);
  CliHull hull;
  int dim_plus_one = 0;
  in >> dim_plus_one >> hull.num_facets;
  EXPECT_EQ(dim_plus_one, 7) << text.substr(0, 200);
  for (int f = 0; f < hull.num_facets; ++f) {
    double normal[6];
    double offset = 0.0;
    for (double& c : normal) in >> c;
    in >> offset;
    hull.epsilon = std::min(hull.epsilon, -offset);
  }
  int zero = -1;
  int two = 0;
  double area = 0.0;
  in >> zero >> two >> area >> hull.volume;
  EXPECT_TRUE(in && zero == 0 && two == 2) << "unexpected qhull output:\n" << text.substr(0, 400);
  return hull;
}

TEST(QualityAgainstQhullProgram, EpsilonAndVolumeAgreeOnRandomGrasps) {
  if (!HaveQhull()) GTEST_SKIP() << "the qhull program (Debian qhull-bin) is not installed";
  QualityParams params = testing::RandomGraspParams();
  QualityParams with_volume = params;
  with_volume.need_volume = true;
  int closure = 0;
  for (int i = 0; i < 24; ++i) {
    // mostly small grasps (the program is as slow as the reference), two of 12 contacts
    const std::vector<Contact> contacts =
        i < 22 ? testing::RandomGrasp(5000 + i, 3, 8) : testing::RandomGrasp(5000 + i, 12, 12);
    const std::vector<Wrench> wrenches = GraspWrenches(contacts, params);
    const CliHull cli = RunQhullCli(wrenches);
    const GraspQuality reference = EvaluateGraspReference(contacts, params);
    const GraspQuality fast = EvaluateGrasp(contacts, with_volume);
    closure += reference.force_closure;
    EXPECT_GT(cli.num_facets, 0);
    EXPECT_NEAR(reference.epsilon, cli.epsilon, 1e-9) << "grasp " << i;
    EXPECT_NEAR(fast.epsilon, cli.epsilon, 1e-9) << "grasp " << i;
    EXPECT_NEAR(reference.volume, cli.volume, 1e-9 * cli.volume) << "grasp " << i;
    EXPECT_NEAR(fast.volume, cli.volume, 1e-9 * cli.volume) << "grasp " << i;
    EXPECT_EQ(reference.force_closure, cli.epsilon > kForceClosureTolerance) << "grasp " << i;
  }
  EXPECT_GT(closure, 3);
  EXPECT_LT(closure, 21);
}

TEST(QualityAgainstQhullProgram, CubeGraspAgrees) {
  if (!HaveQhull()) GTEST_SKIP() << "the qhull program (Debian qhull-bin) is not installed";
  std::vector<Contact> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    for (double s : {1.0, -1.0}) {
      Contact c;
      c.p_W = s * Eigen::Vector3d::Unit(axis);
      c.n_W = -c.p_W;
      contacts.push_back(c);
    }
  }
  QualityParams params;
  params.edges = 4;
  params.torque_scale = std::sqrt(3.0);
  params.need_volume = true;
  const CliHull cli = RunQhullCli(GraspWrenches(contacts, params));
  const GraspQuality q = EvaluateGrasp(contacts, params);
  EXPECT_NEAR(cli.epsilon, 0.5 / 3.0, 1e-12);  // mu / 3, see quality_test.cpp
  EXPECT_NEAR(q.epsilon, cli.epsilon, 1e-12);
  EXPECT_NEAR(q.volume, cli.volume, 1e-9 * cli.volume);
}

}  // namespace
}  // namespace graspsim::planner
