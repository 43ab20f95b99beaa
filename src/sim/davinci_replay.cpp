#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/sim/davinci_replay.hpp>

namespace sarpd::sim {

void DavinciReplayOptions::validate() const {
  if (!std::isfinite(frame_rate_hz) || frame_rate_hz <= 0.0 || frame_rate_hz > 10000.0)
    throw Error::inOptions("DavinciReplayOptions", "frame_rate_hz",
                           fmt::format("must be in (0, 10000] Hz, got {}", frame_rate_hz));
  ik.validate();
}

DavinciReplay replayDavinciRecording(const DavinciRecording& recording, const kinematics::Psm& psm,
                                     const DavinciReplayOptions& options) {
  options.validate();
  if (recording.size() == 0 || recording.jaw.size() != recording.size())
    throw Error("replayDavinciRecording: the recording must have frames, one jaw per frame");
  DavinciReplay replay;
  replay.frame_rate_hz = options.frame_rate_hz;
  replay.T_base_tip = recording.T_base_tip;
  kinematics::PsmJoints seed{};
  bool have_seed = false;
  for (std::size_t f = 0; f < recording.size(); ++f) {
    const kinematics::IkResult r =
        have_seed ? kinematics::ik(psm, recording.T_base_tip[f], seed, options.ik)
                  : kinematics::ik(psm, recording.T_base_tip[f], {}, options.ik);
    replay.q.push_back(r.q);
    replay.status.push_back(r.status);
    if (r.status == kinematics::IkStatus::kOk) {
      ++replay.reachable;
    } else if (std::isfinite(r.position_error_m)) {
      replay.worst_position_error_m = std::max(replay.worst_position_error_m, r.position_error_m);
    }
    // A clamped solution is still where the slave goes: the next frame starts from it.
    if (r.status != kinematics::IkStatus::kUnreachable) {
      seed = r.q;
      have_seed = true;
    }
    replay.jaw.push_back(std::clamp(recording.jaw[f], psm.tool().jaw_min, psm.tool().jaw_max));
  }
  return replay;
}

TimeNs DavinciReplay::duration() const {
  if (q.empty()) return 0;
  return teleop::secondsToNs(static_cast<double>(q.size() - 1) / frame_rate_hz);
}

std::pair<std::size_t, double> DavinciReplay::locate(TimeNs t) const {
  if (q.size() < 2 || t <= 0) return {0, 0.0};
  const double x = teleop::nsToSeconds(t) * frame_rate_hz;
  const double last = static_cast<double>(q.size() - 1);
  if (x >= last) return {q.size() - 1, 0.0};
  const double i = std::floor(x);
  return {static_cast<std::size_t>(i), x - i};
}

kinematics::PsmJoints DavinciReplay::jointsAt(TimeNs t) const {
  const auto [i, f] = locate(t);
  if (f == 0.0) return q.at(i);
  kinematics::PsmJoints out{};
  for (std::size_t j = 0; j < out.size(); ++j)
    out[j] = q[i][j] + f * (q[i + 1][j] - q[i][j]);
  return out;
}

Pose DavinciReplay::targetAt(TimeNs t) const {
  const auto [i, f] = locate(t);
  if (f == 0.0) return T_base_tip.at(i);
  const Pose& A = T_base_tip[i];
  const Pose& B = T_base_tip[i + 1];
  Pose out = Pose::Identity();
  out.translation() = A.translation() + f * (B.translation() - A.translation());
  out.linear() =
      geometry::slerpShorterArc(geometry::Quat(A.linear()), geometry::Quat(B.linear()), f)
          .toRotationMatrix();
  return out;
}

double DavinciReplay::jawAt(TimeNs t) const {
  const auto [i, f] = locate(t);
  if (f == 0.0) return jaw.at(i);
  return jaw[i] + f * (jaw[i + 1] - jaw[i]);
}

}  // namespace sarpd::sim
