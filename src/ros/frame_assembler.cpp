#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/frame_assembler.hpp>

namespace sarpd::ros1 {

namespace {

void requireTolerance(const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0)
    throw Error::inOptions("FrameAssemblerOptions", field,
                           fmt::format("must be in [0, 1] s, got {}", value));
}

TimeNs distance(TimeNs a, TimeNs b) {
  return a > b ? a - b : b - a;
}

}  // namespace

void FrameAssemblerOptions::validate() const {
  if (arms == 0 || arms > 15)
    throw Error::inOptions("FrameAssemblerOptions", "arms",
                           fmt::format("must be in [1, 15], got {}", arms));
  requireTolerance("stereo_tolerance_s", stereo_tolerance_s);
  requireTolerance("joint_tolerance_s", joint_tolerance_s);
  if (max_images == 0)
    throw Error::inOptions("FrameAssemblerOptions", "max_images", "must be at least 1");
  if (max_joint_samples < 2)
    throw Error::inOptions("FrameAssemblerOptions", "max_joint_samples",
                           fmt::format("must be at least 2, got {}", max_joint_samples));
}

FrameAssembler::FrameAssembler(FrameAssemblerOptions options) : options_(options) {
  options_.validate();
  stereo_tolerance_ = teleop::secondsToNs(options_.stereo_tolerance_s);
  joint_tolerance_ = teleop::secondsToNs(options_.joint_tolerance_s);
  joints_.resize(options_.arms);
  jaws_.resize(options_.arms);
  setpoints_.resize(options_.arms);
}

void FrameAssembler::addImage(std::deque<Image>& images, TimeNs stamp, cv::Mat image,
                              std::size_t max) {
  // Kept in stamp order; a late one goes into its place.
  const auto at = std::upper_bound(images.begin(), images.end(), stamp,
                                   [](TimeNs s, const Image& i) { return s < i.stamp; });
  images.insert(at, Image{stamp, std::move(image)});
  while (images.size() > max)
    images.pop_front();
}

void FrameAssembler::addLeft(TimeNs stamp, cv::Mat image) {
  if (done_until_ && stamp <= *done_until_) {
    ++dropped_;
    return;
  }
  addImage(left_, stamp, std::move(image), options_.max_images);
}

void FrameAssembler::addRight(TimeNs stamp, cv::Mat image) {
  addImage(right_, stamp, std::move(image), options_.max_images);
}

template <typename T>
void FrameAssembler::addSample(std::deque<Sample<T>>& samples, TimeNs stamp, const T& value) {
  // A sample older than the newest is out of order: the nearest-sample rule needs them sorted.
  if (!samples.empty() && stamp < samples.back().stamp) return;
  samples.push_back({stamp, value});
  while (samples.size() > options_.max_joint_samples)
    samples.pop_front();
}

void FrameAssembler::addJoints(std::size_t arm, TimeNs stamp, const kinematics::PsmJoints& q) {
  if (arm >= joints_.size())
    throw Error(fmt::format("FrameAssembler: arm {} of {}", arm, joints_.size()));
  addSample(joints_[arm], stamp, q);
}

void FrameAssembler::addSetpoint(std::size_t arm, TimeNs stamp, const kinematics::PsmJoints& q) {
  if (arm >= setpoints_.size())
    throw Error(fmt::format("FrameAssembler: arm {} of {}", arm, setpoints_.size()));
  addSample(setpoints_[arm], stamp, q);
}

void FrameAssembler::addJaw(std::size_t arm, TimeNs stamp, double jaw) {
  if (arm >= jaws_.size())
    throw Error(fmt::format("FrameAssembler: arm {} of {}", arm, jaws_.size()));
  addSample(jaws_[arm], stamp, jaw);
}

template <typename T>
FrameAssembler::Found FrameAssembler::nearest(const std::deque<Sample<T>>& samples, TimeNs stamp,
                                              T& out) const {
  // The first sample at or after the stamp decides; before it comes, a later one might be nearer.
  const auto after = std::lower_bound(samples.begin(), samples.end(), stamp,
                                      [](const Sample<T>& s, TimeNs t) { return s.stamp < t; });
  if (after == samples.end()) {
    // None yet; but the newest may already be as near as any later one can be.
    if (!samples.empty() && samples.back().stamp == stamp) {
      out = samples.back().value;
      return Found::kYes;
    }
    return Found::kNotYet;
  }
  auto best = after;
  if (after != samples.begin() &&
      distance(std::prev(after)->stamp, stamp) < distance(after->stamp, stamp))
    best = std::prev(after);
  if (distance(best->stamp, stamp) > joint_tolerance_)
    return after == samples.begin() ? Found::kNoneBefore : Found::kTooFar;
  out = best->value;
  return Found::kYes;
}

FrameAssembler::Taken FrameAssembler::take() {
  Taken taken;
  // Newest left image first: the console shows the newest frame it can complete.
  for (auto l = left_.rbegin(); l != left_.rend(); ++l) {
    const auto r =
        std::min_element(right_.begin(), right_.end(), [&](const Image& a, const Image& b) {
          return distance(a.stamp, l->stamp) < distance(b.stamp, l->stamp);
        });
    if (r == right_.end() || distance(r->stamp, l->stamp) > stereo_tolerance_) continue;
    AssembledFrame frame;
    frame.stamp = l->stamp;
    frame.left = l->image;
    frame.right = r->image;
    bool waiting = false;
    bool too_far = false;
    bool before_joints = false;
    for (std::size_t a = 0; a < options_.arms; ++a) {
      kinematics::PsmJoints q{};
      double jaw = 0.0;
      const Found fq = nearest(joints_[a], l->stamp, q);
      const Found fj = nearest(jaws_[a], l->stamp, jaw);
      waiting = waiting || fq == Found::kNotYet || fj == Found::kNotYet;
      too_far = too_far || fq == Found::kTooFar || fj == Found::kTooFar;
      before_joints = before_joints || fq == Found::kNoneBefore || fj == Found::kNoneBefore;
      frame.q.push_back(q);
      frame.jaw.push_back(jaw);
    }
    if (waiting && !too_far && !before_joints) continue;
    // The setpoints when every arm has one already; else none (they only teach the predictor).
    std::vector<kinematics::PsmJoints> setpoints;
    for (std::size_t a = 0; a < options_.arms; ++a) {
      kinematics::PsmJoints q{};
      if (nearest(setpoints_[a], l->stamp, q) != Found::kYes) break;
      setpoints.push_back(q);
    }
    if (setpoints.size() == options_.arms) frame.q_setpoint = std::move(setpoints);
    // This pair is done with, and every older one: a frame is shown, or dropped once.
    const TimeNs stamp = l->stamp;
    done_until_ = stamp;
    const std::size_t before = left_.size();
    std::erase_if(left_, [stamp](const Image& i) { return i.stamp <= stamp; });
    std::erase_if(right_, [&](const Image& i) { return i.stamp <= stamp + stereo_tolerance_; });
    if (too_far) {
      dropped_ += before - left_.size();
      taken.problem = fmt::format(
          "a stereo frame has no joints within {} s of its stamp: frame dropped (is the robot "
          "side publishing measured_js and jaw/measured_js for every arm?)",
          options_.joint_tolerance_s);
      return taken;
    }
    if (before_joints) {
      dropped_ += before - left_.size();
      return taken;
    }
    dropped_ += before - left_.size() - 1;
    frame.index = ++assembled_;
    taken.frame = std::move(frame);
    return taken;
  }
  return taken;
}

void FrameAssembler::clear() {
  done_until_.reset();
  left_.clear();
  right_.clear();
  for (auto& j : joints_)
    j.clear();
  for (auto& j : jaws_)
    j.clear();
  for (auto& j : setpoints_)
    j.clear();
}

}  // namespace sarpd::ros1
