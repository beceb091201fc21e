// Which files a static GET may serve: regular files inside the root, nothing else.
#include <gtest/gtest.h>

#include <filesystem>

#include "planner/serve/serve.h"
#include "tests/sim/mesh_test_shapes.h"

namespace graspsim::serve {
namespace {

namespace fs = std::filesystem;

struct Tree {
  sim::testing::TempDir dir;
  std::string root, secret;
  Tree() {
    root = dir.File("root");
    fs::create_directories(fs::path(root) / "sub");
    dir.Write("root/index.html", "<html>");
    dir.Write("root/sub/app.js", "js");
    secret = dir.Write("secret.txt", "secret");
    fs::create_symlink(secret, fs::path(root) / "link_out.txt");
    fs::create_symlink(fs::path(root) / "sub" / "app.js", fs::path(root) / "link_in.js");
  }
};

TEST(ServedFile, ServesRegularFilesInsideTheRoot) {
  const Tree t;
  ASSERT_TRUE(ServedFile(t.root, "index.html"));
  EXPECT_EQ(fs::path(*ServedFile(t.root, "index.html")).filename(), "index.html");
  EXPECT_TRUE(ServedFile(t.root, "sub/app.js"));
  EXPECT_TRUE(ServedFile(t.root, "./sub/app.js"));
  EXPECT_TRUE(ServedFile(t.root, "link_in.js"));  // a link that stays inside
}

TEST(ServedFile, RefusesPathTraversal) {
  const Tree t;
  ASSERT_TRUE(fs::exists(t.secret));
  EXPECT_FALSE(ServedFile(t.root, "../secret.txt"));
  EXPECT_FALSE(ServedFile(t.root, "sub/../../secret.txt"));
  EXPECT_FALSE(ServedFile(t.root, "sub/../index.html"));  // no ".." at all, even inside
  EXPECT_FALSE(ServedFile(t.root, t.secret));              // absolute
  EXPECT_FALSE(ServedFile(t.root, "/etc/passwd"));
  EXPECT_FALSE(ServedFile(t.root, "..\\secret.txt"));
  EXPECT_FALSE(ServedFile(t.root, "link_out.txt"));        // a link out of the root
  EXPECT_FALSE(ServedFile(t.root, std::string("index.html\0.png", 15)));
}

TEST(ServedFile, RefusesFoldersMissingFilesAndAMissingRoot) {
  const Tree t;
  EXPECT_FALSE(ServedFile(t.root, "sub"));
  EXPECT_FALSE(ServedFile(t.root, "missing.js"));
  EXPECT_FALSE(ServedFile(t.root, ""));
  EXPECT_FALSE(ServedFile(t.dir.File("no_such_root"), "index.html"));
}

}  // namespace
}  // namespace graspsim::serve
