#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/common/inside_folder.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd {
namespace {

namespace fs = std::filesystem;
using sarpd::testing::errorOf;

std::string problemWith(const fs::path& dir, std::string_view name) {
  return errorOf([&] { (void)relativePathInside(dir, name, "index.json", "frames[3].left"); });
}

TEST(RelativePathInside, GivesTheNormalRelativePath) {
  const fs::path dir = sarpd::testing::testDirectory();
  EXPECT_EQ(relativePathInside(dir, "frames/000001_left.png", "i", "f"),
            fs::path("frames/000001_left.png"));
  EXPECT_EQ(relativePathInside(dir, "./frames//a.png", "i", "f"), fs::path("frames/a.png"));
  EXPECT_EQ(relativePathInside(dir, "not/there/yet.png", "i", "f"), fs::path("not/there/yet.png"));
}

TEST(RelativePathInside, RefusesEveryWayOutOfTheFolderAndNamesFileAndField) {
  const fs::path dir = sarpd::testing::testDirectory();
  EXPECT_EQ(problemWith(dir, "/etc/passwd"),
            "index.json: frames[3].left: '/etc/passwd' must be a path relative to the folder");
  EXPECT_EQ(problemWith(dir, "../x.png"),
            "index.json: frames[3].left: '../x.png' names a file outside the folder");
  EXPECT_EQ(problemWith(dir, "a/../../x.png"),
            "index.json: frames[3].left: 'a/../../x.png' names a file outside the folder");
  // Even a ".." that comes back in: one rule, easy to state.
  EXPECT_EQ(problemWith(dir, "a/../x.png"),
            "index.json: frames[3].left: 'a/../x.png' names a file outside the folder");
  EXPECT_EQ(problemWith(dir, ""),
            "index.json: frames[3].left: empty: expected a path relative to the folder");
  EXPECT_EQ(problemWith(dir, "."), "index.json: frames[3].left: '.' names the folder, not a file");
  EXPECT_EQ(problemWith(dir, std::string_view("a.png\0/../../etc/passwd", 23)),
            "index.json: frames[3].left: 'a.png?/../../etc/passwd' contains a NUL character");
}

TEST(RelativePathInside, FollowsLinksAndRefusesOnesThatLeadOut) {
  const fs::path root = sarpd::testing::testDirectory();
  const fs::path dir = root / "dataset";
  fs::create_directories(dir / "frames");
  sarpd::testing::writeText(root / "secret.txt", "outside");
  sarpd::testing::writeText(dir / "frames" / "a.png", "inside");
  fs::create_symlink(root / "secret.txt", dir / "frames" / "b.png");
  fs::create_directory_symlink(root, dir / "up");
  fs::create_symlink(dir / "frames" / "a.png", dir / "c.png");
  EXPECT_EQ(problemWith(dir, "frames/b.png"),
            "index.json: frames[3].left: 'frames/b.png' leads outside the folder (through a link)");
  EXPECT_EQ(
      problemWith(dir, "up/secret.txt"),
      "index.json: frames[3].left: 'up/secret.txt' leads outside the folder (through a link)");
  EXPECT_EQ(relativePathInside(dir, "c.png", "i", "f"), fs::path("c.png"));  // a link inside
}

}  // namespace
}  // namespace sarpd
