// The console's tracker stage (tracker_runner.hpp) on a real tracker: lock-step tracking on the
// caller's thread, and the worker thread with its "latest value" slots, which the tsan preset
// runs (console_realtime_test).

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/console/tracker_runner.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>
#include <sarpd/tracking/tracker_tool.hpp>

namespace sarpd::console {
namespace {

using geometry::Pose;
using tracking::HandEyeTracker;
using tracking::ToolTrackResult;

constexpr std::int64_t kFramePeriodNs = 33'333'333;

/// The hand-eye of the tracker tests' scene (tracking_test_scene.hpp): PSM1's base beside and
/// above the camera, so that the tool is in view.
Pose handEye() {
  Pose T = Pose::Identity();
  T.linear() << 0.8716, 0.0, 0.4903, 0.0, -1.0, 0.0, 0.4903, 0.0, -0.8716;
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  T.translation() = geometry::Vec3(0.09, 0.0, -0.05);
  return T;
}

/// A needle driver on a PSM in front of the tracker tests' rig at a quarter of its size: the
/// tracker's work grows with the image, and these tests are about the runner's threads, not
/// about how well it tracks.
class TrackedTool {
 public:
  TrackedTool()
      : psm_(kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006")) {
    camera::StereoRig rig;
    rig.left.width = 720;
    rig.left.height = 576;
    rig.left.K = {800.0, 800.0, 360.0, 288.0};
    rig.right = rig.left;
    rig.T_right_left.translation() = geometry::Vec3(-0.0055, 0.0, 0.0);
    rig_ = rig.resampled(180, 144);
  }

  /// Without the region-based search and the window solve, which take most of a frame's time
  /// (the search a third of a second under ASan) and nothing of the runner's.
  [[nodiscard]] HandEyeTracker tracker() const {
    tracking::HandEyeTrackerOptions options;
    options.acquisition.enabled = false;
    options.window.enabled = false;
    return HandEyeTracker(
        rig_, {tracking::makeTrackerTool("PSM1", psm_.tool().geometry, handEye())}, options);
  }

  /// Frame k with images of its own (plain tissue colour: the tracker finds nothing in them but
  /// still rasters the tool, cuts its templates and searches) and the joints of a slow sweep, or
  /// no joints (a per-tool problem, tracked quickly).
  [[nodiscard]] TrackerFrame frame(int k, bool with_joints = true) const {
    TrackerFrame f;
    f.stamp_ns = k * kFramePeriodNs;
    f.left = cv::Mat(rig_.left.height, rig_.left.width, CV_8UC3, cv::Scalar(70, 80, 170));
    f.right = f.left.clone();
    f.tools.resize(1);
    if (with_joints) {
      const double t = static_cast<double>(k) / 30.0;
      const kinematics::PsmJoints q{0.10 + 0.04 * std::sin(0.9 * t), 0.02 * std::sin(1.3 * t),
                                    0.16 + 0.01 * std::sin(t),       0.3 * std::sin(0.7 * t),
                                    0.3 * std::sin(1.1 * t),         0.2 * std::sin(0.8 * t)};
      f.tools[0].fk = psm_.fk(q, 0.3);
    }
    return f;
  }

 private:
  kinematics::Psm psm_;
  camera::StereoRig rig_;
};

TEST(TrackerRunner, SynchronouslyEachFrameIsTrackedWithinSubmit) {
  const TrackedTool scene;
  // The same frames given to a tracker of its own: what the runner shows is what the tracker
  // made of that very frame.
  HandEyeTracker reference = scene.tracker();
  TrackerRunner runner(scene.tracker(), TrackerRunner::Mode::kSynchronous);

  // Before any frame: the calibration, initialising.
  const TrackerSnapshot before = runner.latest();
  EXPECT_FALSE(before.stamp_ns.has_value());
  EXPECT_EQ(before.frames_tracked, 0U);
  ASSERT_EQ(before.results.size(), 1U);
  EXPECT_TRUE(before.results[0].T_cam_base.isApprox(handEye()));

  // Good frames and bad ones (no joints, a wrong image size, no observation for the tool): a bad
  // frame is the tool's problem, tracked and counted like any other, never the runner's error.
  std::vector<TrackerFrame> frames;
  frames.push_back(scene.frame(0));
  frames.push_back(scene.frame(1, false));
  frames.push_back(scene.frame(2));
  frames.back().left = cv::Mat(72, 90, CV_8UC3, cv::Scalar::all(0));
  frames.push_back(scene.frame(3));
  frames.back().tools.clear();
  frames.push_back(scene.frame(4));
  const std::vector<bool> bad{false, true, true, true, false};

  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    const TrackerFrame& f = frames[i];
    const std::vector<ToolTrackResult> expected =
        reference.track(f.stamp_ns, f.left, f.right, f.tools);
    ASSERT_EQ(expected.size(), 1U);
    ASSERT_EQ(expected[0].problem == tracking::TrackProblem::kNone, !bad[i])
        << expected[0].problemText();
    runner.submit(f);  // a copy that shares the images, as the console's

    // No drain(): in lock-step the frame is tracked by the time submit returns.
    const TrackerSnapshot s = runner.latest();
    ASSERT_TRUE(s.stamp_ns.has_value());
    EXPECT_EQ(*s.stamp_ns, f.stamp_ns);
    EXPECT_EQ(s.frames_tracked, i + 1);
    EXPECT_EQ(s.frames_dropped, 0U);
    EXPECT_TRUE(s.error.empty()) << s.error;
    ASSERT_EQ(s.results.size(), 1U);
    EXPECT_EQ(s.results[0].problem, expected[0].problem);
    EXPECT_EQ(s.results[0].status, expected[0].status);
    EXPECT_EQ(s.results[0].templates, expected[0].templates);
    EXPECT_TRUE(s.results[0].T_cam_base.isApprox(expected[0].T_cam_base, 1e-12));
  }
}

// A producer hands frames over faster than the tracker takes them while this thread polls the
// results, as the console's display does: every frame is either tracked or counted as dropped, the
// newest one is always tracked, and what the display sees never goes back in time nor mixes two
// frames.
TEST(TrackerRunner, AsynchronouslyTheNewestFrameIsTrackedAndEveryOtherCounted) {
  const TrackedTool scene;
  constexpr int kFrames = 50;
  // Every third frame without joints: its results carry a problem, the others none, so a
  // snapshot whose results are not its stamp's frame shows.
  const auto hasJoints = [](std::int64_t k) { return k % 3 != 2; };
  // Made beforehand, so that the producer does nothing but hand them over.
  std::vector<TrackerFrame> frames;
  for (int k = 0; k < kFrames; ++k)
    frames.push_back(scene.frame(k, hasJoints(k)));
  const std::int64_t last_stamp = frames.back().stamp_ns;

  TrackerRunner runner(scene.tracker(), TrackerRunner::Mode::kAsynchronous);
  runner.drain();  // nothing submitted yet: returns at once
  EXPECT_FALSE(runner.latest().stamp_ns.has_value());

  // Bursts of frames as fast as the producer can hand them over, most dropped, and between
  // them a wait until the burst's newest frame is tracked (a poll of its own, bounded): the
  // production spans several tracked frames on any machine (a frame takes milliseconds under
  // ASan, tens of them under TSan), which this thread sees while it polls.
  constexpr int kBurst = 10;
  std::atomic<bool> produced{false};
  std::thread producer([&] {
    for (int k = 0; k < kFrames; ++k) {
      runner.submit(std::move(frames[static_cast<std::size_t>(k)]));
      if ((k + 1) % kBurst != 0 || k + 1 == kFrames) continue;
      for (int i = 0; i < 2000; ++i) {
        const TrackerSnapshot s = runner.latest();
        if (s.frames_tracked + s.frames_dropped == static_cast<std::uint64_t>(k + 1)) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    produced = true;
  });

  // One poll's checks. The polling stops at the first failure: one message, not thousands.
  std::int64_t last_seen = -1;
  std::uint64_t last_tracked = 0;
  std::uint64_t last_dropped = 0;
  int polls = 0;
  int changes = 0;
  const auto poll = [&] {
    const TrackerSnapshot s = runner.latest();
    ++polls;
    EXPECT_GE(s.frames_tracked, last_tracked);
    EXPECT_GE(s.frames_dropped, last_dropped);
    last_tracked = s.frames_tracked;
    last_dropped = s.frames_dropped;
    EXPECT_LE(s.frames_tracked + s.frames_dropped, static_cast<std::uint64_t>(kFrames));
    EXPECT_TRUE(s.error.empty()) << s.error;
    EXPECT_EQ(s.results.size(), 1U);
    if (s.stamp_ns.has_value() && s.results.size() == 1) {
      const std::int64_t stamp = *s.stamp_ns;
      EXPECT_EQ(stamp % kFramePeriodNs, 0) << stamp;
      EXPECT_EQ(s.results[0].problem == tracking::TrackProblem::kNone,
                hasJoints(stamp / kFramePeriodNs))
          << stamp << ": " << s.results[0].problemText();
      EXPECT_GE(stamp, last_seen);
      if (stamp != last_seen) ++changes;
      last_seen = stamp;
    }
  };
  while (!produced && !HasFailure()) {
    poll();
    std::this_thread::yield();
  }
  producer.join();
  // The last frame (with joints: tens of milliseconds) is most likely still pending or being
  // tracked: drain() waits for it.
  runner.drain();
  const TrackerSnapshot s = runner.latest();
  EXPECT_EQ(s.frames_tracked + s.frames_dropped, static_cast<std::uint64_t>(kFrames));
  ASSERT_TRUE(s.stamp_ns.has_value());
  EXPECT_EQ(*s.stamp_ns, last_stamp);
  EXPECT_TRUE(s.error.empty()) << s.error;
  ASSERT_EQ(s.results.size(), 1U);
  EXPECT_EQ(s.results[0].problem == tracking::TrackProblem::kNone, hasJoints(kFrames - 1));
  std::printf("%llu tracked (%.1f ms each), %llu dropped; %d polls saw %d of the tracked frames\n",
              static_cast<unsigned long long>(s.frames_tracked), 1e3 * s.mean_track_s,
              static_cast<unsigned long long>(s.frames_dropped), polls, changes);
}

// The worker tracks a copy: the caller's images are its own again as soon as submit returns, to
// reuse or draw into, whatever the worker is doing (before, the console's pixels were shared and
// freed by whichever thread let go last).
TEST(TrackerRunner, AsynchronouslyTheCallersImagesAreNotSharedWithTheWorker) {
  const TrackedTool scene;
  TrackerRunner runner(scene.tracker(), TrackerRunner::Mode::kAsynchronous);
  for (int k = 0; k < 4; ++k) {
    TrackerFrame f = scene.frame(k);
    std::array<cv::Mat, 2> mine{f.left, f.right};
    runner.submit(std::move(f));
    for (cv::Mat& image : mine) {
      ASSERT_NE(image.u, nullptr);
      EXPECT_EQ(image.u->refcount, 1) << "frame " << k;
      image.setTo(cv::Scalar::all(0));
    }
  }
  runner.drain();
  const TrackerSnapshot s = runner.latest();
  EXPECT_EQ(s.frames_tracked + s.frames_dropped, 4U);
  ASSERT_TRUE(s.stamp_ns.has_value());
  EXPECT_EQ(*s.stamp_ns, 3 * kFramePeriodNs);
}

// The console may be torn down at any point of the worker's work: before it woke, while it
// tracks with a frame waiting behind it, or idle. The destructor joins it: nothing holds the
// images afterwards, and writing them races with no one (what TSan would see otherwise).
TEST(TrackerRunner, DestroyedWithFramesPendingItJoinsItsWorkerAndLetsGoOfTheImages) {
  const TrackedTool scene;
  for (int round = 0; round < 8; ++round) {
    SCOPED_TRACE(round);
    std::vector<cv::Mat> images;
    {
      TrackerRunner runner(scene.tracker(), TrackerRunner::Mode::kAsynchronous);
      for (int k = 0; k < round % 4 * 2; ++k) {
        TrackerFrame f = scene.frame(k);
        images.push_back(f.left);
        images.push_back(f.right);
        runner.submit(std::move(f));
      }
      // In the later rounds destroyed once the worker has tracked a frame: it is then tracking
      // the newest (with none or one waiting) or idle. Bounded: a worker that never tracks fails
      // the other tests rather than hanging this one.
      if (round >= 4 && !images.empty()) {
        for (int i = 0; i < 2000 && runner.latest().frames_tracked == 0; ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    for (cv::Mat& image : images) {
      ASSERT_NE(image.u, nullptr);
      EXPECT_EQ(image.u->refcount, 1);
      for (int y = 0; y < image.rows; ++y)
        image.at<cv::Vec3b>(y, 0) = cv::Vec3b(255, 255, 255);
    }
  }
}

// When the tracker throws (a bug), the runner records the error and calls it no more. Not
// tested: HandEyeTracker turns every bad input into a per-tool problem (the images' size and
// type, missing or non-finite joints, missing observations; see the first test), so no real
// input makes it throw.

}  // namespace
}  // namespace sarpd::console
