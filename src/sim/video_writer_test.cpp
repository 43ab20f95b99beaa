#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/video_writer.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;

// A moving bright square on a dark background, so that frames differ.
cv::Mat frameAt(int i, cv::Size size) {
  cv::Mat f(size, CV_8UC3, cv::Scalar(30, 20, 10));
  cv::rectangle(f, cv::Rect(10 + 4 * i, 20, 40, 40), cv::Scalar(40, 200, 250), cv::FILLED);
  return f;
}

TEST(VideoWriter, WritesH264Mp4ThatReadsBack) {
  const fs::path tmp = sarpd::testing::testDirectory();
  const cv::Size size(320, 240);
  const fs::path path = tmp / "demo.mp4";
  VideoWriter w;
  w.open(path, 30.0, size);
  ASSERT_TRUE(w.isOpen());
  // Debian's OpenCV has FFmpeg, and Debian's FFmpeg has libx264.
  EXPECT_TRUE(w.fallbackMessage().empty()) << w.fallbackMessage();
  EXPECT_EQ(w.codec(), sarpd::sim::VideoCodec::kH264);
  for (int i = 0; i < 30; ++i)
    w.write(frameAt(i, size));
  // Nothing named demo.mp4 until it is finished.
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(w.framesWritten(), 30u);
  const fs::path written = w.close();
  EXPECT_EQ(written, path);
  EXPECT_FALSE(w.isOpen());
  EXPECT_FALSE(fs::exists(tmp / "demo.partial.mp4"));

  cv::VideoCapture cap(written.string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), size.width);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), size.height);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 30);
  int decoded = 0;
  cv::Mat f;
  cv::Mat first;
  while (cap.read(f)) {
    if (decoded == 0) first = f.clone();
    ++decoded;
  }
  EXPECT_EQ(decoded, 30);
  // The square is where it was drawn (lossy codec: compare a pixel inside it loosely).
  ASSERT_FALSE(first.empty());
  const cv::Vec3b inside = first.at<cv::Vec3b>(40, 30);
  EXPECT_GT(inside[2], 180);
  EXPECT_LT(inside[0], 100);
}

TEST(VideoWriter, WrongFrameThrowsAndWritesNothing) {
  const fs::path tmp = sarpd::testing::testDirectory();
  VideoWriter w;
  w.open(tmp / "demo.mp4", 25.0, {64, 48});
  EXPECT_THROW(w.write(cv::Mat(48, 65, CV_8UC3, cv::Scalar::all(0))), Error);
  EXPECT_THROW(w.write(cv::Mat(48, 64, CV_8UC1, cv::Scalar::all(0))), Error);
  EXPECT_THROW(w.write(cv::Mat()), Error);
  EXPECT_EQ(w.framesWritten(), 0u);
  w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_EQ(w.framesWritten(), 1u);
}

TEST(VideoWriter, DestroyedWithoutCloseLeavesNothing) {
  const fs::path tmp = sarpd::testing::testDirectory();
  {
    VideoWriter w;
    w.open(tmp / "demo.mp4", 25.0, {64, 48});
    for (int i = 0; i < 5; ++i)
      w.write(frameAt(i, {64, 48}));
  }
  EXPECT_TRUE(fs::is_empty(tmp));
}

TEST(VideoWriter, UnwritablePathThrowsNamingIt) {
  const fs::path tmp = sarpd::testing::testDirectory();
  const fs::path blocker = tmp / "file";
  std::ofstream(blocker) << "x";
  const fs::path path = blocker / "demo.mp4";
  VideoWriter w;
  try {
    w.open(path, 30.0, {64, 48});
    FAIL() << "expected sarpd::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(w.isOpen());
  EXPECT_THROW(w.open(tmp / "missing" / "demo.mp4", 30.0, {64, 48}), Error);
  EXPECT_THROW(w.open(tmp / "demo.mp4", 0.0, {64, 48}), Error);
  EXPECT_THROW(w.open(tmp / "demo.mp4", 30.0, {0, 48}), Error);
  EXPECT_THROW(w.write(frameAt(0, {64, 48})), Error);  // not open
  EXPECT_THROW((void)w.close(), Error);
}

}  // namespace
}  // namespace sarpd::sim
