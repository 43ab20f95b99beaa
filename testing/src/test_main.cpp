// The main() of every sarpd test binary (sarpd_add_test): GoogleTest's, plus one thing.
//
// CTest runs each GoogleTest suite in one process (cmake/GTestSuites.cmake), so a test must not
// depend on what the tests before it did to the process. One thing they share is OpenCV's
// global random generator (cv::theRNG(), behind cv::randn and cv::randu), which the tests'
// synthetic scenes draw their noise from: a test that ran after another drew other noise than it
// did alone, and the tool search of ToolAcquirer.FindsTheToolFrom15mmAnd8Degrees then scored
// below its bound. Each test therefore starts with the generator as a new process has it; a test
// that wants other draws still sets cv::theRNG().state itself.

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace {

class FreshOpenCvRandomGenerator : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo& /*test*/) override { cv::theRNG() = cv::RNG(); }
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // GoogleTest owns and deletes the listeners it is given.
  ::testing::UnitTest::GetInstance()->listeners().Append(new FreshOpenCvRandomGenerator);
  return RUN_ALL_TESTS();
}
