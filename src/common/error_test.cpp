#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>

namespace sarpd {
namespace {

TEST(Error, InFileNamesFileFieldAndProblem) {
  const Error e = Error::inFile("left.yaml", "camera_matrix.data", "expected 9 numbers, got 8");
  EXPECT_STREQ(e.what(), "left.yaml: camera_matrix.data: expected 9 numbers, got 8");
}

TEST(Error, InFileWithoutFieldNamesFile) {
  const Error e = Error::inFile("missing.yaml", "", "cannot open file");
  EXPECT_STREQ(e.what(), "missing.yaml: cannot open file");
}

TEST(Error, InOptionsNamesTypeAndField) {
  const Error e = Error::inOptions("HandEyeFilterOptions", "a", "must be in [0, 1], got 1.5");
  EXPECT_STREQ(e.what(), "HandEyeFilterOptions.a: must be in [0, 1], got 1.5");
}

}  // namespace
}  // namespace sarpd
