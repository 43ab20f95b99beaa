// The checks every incoming ROS message passes before the console uses it (src/ros/
// conversions.cpp: images, joint states, poses, the pedal), then the frame assembler that puts
// the accepted ones back together (src/ros/frame_assembler.cpp), driven by a call sequence drawn
// from the input: any order, any stamps (backwards, equal, far apart), any field values.
// Invariants: what a check accepts is finite and of the calibration's size; what the assembler
// gives out is complete and finite, and its stamps only go forward (until clear()).
#include <cmath>

#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/frame_assembler.hpp>
#include <sarpd/ros/messages.hpp>

#include "support/byte_reader.hpp"
#include "support/fuzz_support.hpp"

namespace {

namespace fz = sarpd::fuzz;
namespace r1 = sarpd::ros1;

constexpr int kWidth = 8;  // the "calibration's" image size: small, so that inputs stay small
constexpr int kHeight = 6;
constexpr std::size_t kArms = 2;

::ros::Time stamp(fz::ByteReader& in) {
  ::ros::Time t;
  t.sec = in.take<std::uint32_t>();
  t.nsec = in.take<std::uint32_t>() % 1'000'000'000u;
  return t;
}

r1::ImageMsg image(fz::ByteReader& in) {
  r1::ImageMsg msg;
  msg.header.stamp = stamp(in);
  static const char* const kEncodings[] = {"bgr8", "rgb8", "mono8", "bgra8", ""};
  const std::uint32_t e = in.below(6);
  msg.encoding = e < 5 ? r1::rosString(kEncodings[e]) : r1::rosString(in.string(12));
  // Mostly the right size, sometimes any.
  const bool any_size = in.below(4) == 0;
  msg.width = any_size ? in.take<std::uint32_t>() : kWidth;
  msg.height = any_size ? in.take<std::uint32_t>() : kHeight;
  const std::uint32_t step = kWidth * 3 + in.below(8);
  msg.step = in.below(4) == 0 ? in.take<std::uint32_t>() : step;
  const std::size_t bytes = static_cast<std::size_t>(step) * kHeight;
  msg.data.resize(in.below(8) == 0 ? in.below(static_cast<std::uint32_t>(bytes)) : bytes);
  for (auto& b : msg.data)
    b = in.take<std::uint8_t>();
  return msg;
}

r1::JointStateMsg jointState(fz::ByteReader& in, std::size_t usual) {
  r1::JointStateMsg msg;
  msg.header.stamp = stamp(in);
  const std::size_t n = in.below(4) == 0 ? in.below(9) : usual;
  msg.position.resize(n);
  for (double& q : msg.position)
    q = in.below(8) == 0 ? in.take<double>() : in.take<std::int16_t>() * 1e-4;
  return msg;
}

/// The stamp of the last frame taken since the assembler was last cleared, if any.
struct LastFrame {
  bool taken = false;
  r1::TimeNs stamp = 0;
};

void feed(fz::ByteReader& in, r1::FrameAssembler& assembler, LastFrame& last) {
  switch (in.below(6)) {
    case 0:
    case 1: {
      const bool left = in.below(2) == 0;
      const r1::ImageMsg msg = image(in);
      const r1::Checked<cv::Mat> img = r1::fromImage(msg, kWidth, kHeight);
      if (!img) {
        fz::check(!img.problem.empty(), "a refused image says why");
        return;
      }
      // BGR from bgr8 and rgb8, grey from mono8 (a mono camera's).
      const int type = msg.encoding == "mono8" ? CV_8UC1 : CV_8UC3;
      fz::check(
          img.value->cols == kWidth && img.value->rows == kHeight && img.value->type() == type,
          "an accepted image is BGR (grey for mono8) of the calibration's size");
      if (left)
        assembler.addLeft(r1::toNs(msg.header.stamp), *img.value);
      else
        assembler.addRight(r1::toNs(msg.header.stamp), *img.value);
      return;
    }
    case 2: {
      const std::size_t arm = in.below(kArms);
      const r1::JointStateMsg msg = jointState(in, 6);
      const auto q = r1::fromPsmJointState(msg);
      if (!q) return fz::check(!q.problem.empty(), "a refused joint state says why");
      for (const double v : *q.value)
        fz::check(std::isfinite(v), "accepted joints are finite");
      assembler.addJoints(arm, r1::toNs(msg.header.stamp), *q.value);
      return;
    }
    case 3: {
      const std::size_t arm = in.below(kArms);
      const r1::JointStateMsg msg = jointState(in, 1);
      const auto jaw = r1::fromSingleJointState(msg);
      if (!jaw) return fz::check(!jaw.problem.empty(), "a refused jaw says why");
      fz::check(std::isfinite(*jaw.value), "an accepted jaw is finite");
      assembler.addJaw(arm, r1::toNs(msg.header.stamp), *jaw.value);
      return;
    }
    case 4: {
      r1::PoseMsg msg;
      msg.position.x = in.take<double>();
      msg.position.y = in.take<double>();
      msg.position.z = in.take<double>();
      const bool unit = in.below(2) == 0;  // often a real quaternion, to reach past the norm
      msg.orientation.x = unit ? 0.0 : in.take<double>();
      msg.orientation.y = unit ? 0.0 : in.take<double>();
      msg.orientation.z = unit ? 0.0 : in.take<double>();
      msg.orientation.w = unit ? 1.0 : in.take<double>();
      const auto T = r1::fromPose(msg);
      if (!T) return fz::check(!T.problem.empty(), "a refused pose says why");
      fz::check(T.value->matrix().allFinite(), "an accepted pose is finite");
      const Eigen::Matrix3d R = T.value->linear();
      fz::check((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6,
                "an accepted pose's rotation is orthonormal");
      return;
    }
    default: {
      if (in.below(16) == 0) {
        last = {};
        return assembler.clear();
      }
      const r1::FrameAssembler::Taken taken = assembler.take();
      if (!taken.frame) return;
      const r1::AssembledFrame& f = *taken.frame;
      fz::check(f.q.size() == kArms && f.jaw.size() == kArms, "a frame has every arm");
      fz::check(f.left.cols == kWidth && f.right.cols == kWidth, "a frame has both images");
      for (const auto& q : f.q)
        for (const double v : q)
          fz::check(std::isfinite(v), "a frame's joints are finite");
      fz::check(!last.taken || f.stamp > last.stamp, "frames go forward in time");
      last = {true, f.stamp};
      return;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fz::ByteReader in(data, size);
  r1::FrameAssembler assembler(r1::FrameAssemblerOptions{.arms = kArms});
  LastFrame last;
  for (int calls = 0; calls < 256 && !in.empty(); ++calls)
    feed(in, assembler, last);
  return 0;
}
