#include <cstdlib>

#include <sarpd/geometry/so3.hpp>
#include <sarpd/ros/base_frame.hpp>

namespace sarpd::ros1 {

namespace {

/// A few of each: the two topics come at the arm's rate, one shortly after the other.
constexpr std::size_t kKept = 16;

}  // namespace

BaseFrameEstimate::BaseFrameEstimate(TimeNs stamp_tolerance_ns) : tolerance_(stamp_tolerance_ns) {}

const BaseFrameEstimate::Stamped* BaseFrameEstimate::match(const std::deque<Stamped>& others,
                                                           TimeNs stamp) const {
  const Stamped* best = nullptr;
  for (const Stamped& s : others) {
    const TimeNs d = std::llabs(s.stamp - stamp);
    if (d <= tolerance_ && (best == nullptr || d < std::llabs(best->stamp - stamp))) best = &s;
  }
  return best;
}

void BaseFrameEstimate::keep(std::deque<Stamped>& samples, TimeNs stamp, const Pose& T) {
  samples.push_back({stamp, T});
  while (samples.size() > kKept)
    samples.pop_front();
}

void BaseFrameEstimate::addMeasured(TimeNs stamp, const Pose& T_frame_tip) {
  if (const Stamped* local = match(local_, stamp)) {
    Pose T = T_frame_tip * local->T.inverse();
    T.linear() = geometry::so3Orthonormalize(T.linear());
    estimate_ = T;
    ++pairs_;
  }
  keep(measured_, stamp, T_frame_tip);
}

void BaseFrameEstimate::addLocal(TimeNs stamp, const Pose& T_base_tip) {
  if (const Stamped* measured = match(measured_, stamp)) {
    Pose T = measured->T * T_base_tip.inverse();
    T.linear() = geometry::so3Orthonormalize(T.linear());
    estimate_ = T;
    ++pairs_;
  }
  keep(local_, stamp, T_base_tip);
}

}  // namespace sarpd::ros1
