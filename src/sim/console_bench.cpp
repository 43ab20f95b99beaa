#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/console.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/console_bench.hpp>
#include <sarpd/sim/console_setup.hpp>

namespace sarpd::sim {

namespace {

using Clock = std::chrono::steady_clock;

/// The link's end at the console: the newest frame that arrived, and when.
class ArrivalSlot {
 public:
  /// A frame arrives; one still waiting is replaced (returns true: it was skipped).
  bool put(std::size_t frame, Clock::time_point at) {
    const std::lock_guard lock(mutex_);
    const bool replaced = waiting_.has_value();
    waiting_ = std::pair{frame, at};
    wake_.notify_one();
    return replaced;
  }
  void close() {
    const std::lock_guard lock(mutex_);
    closed_ = true;
    wake_.notify_one();
  }
  /// The newest frame, waiting at most until `until`; nullopt then or once closed and empty.
  std::optional<std::pair<std::size_t, Clock::time_point>> take(Clock::time_point until) {
    std::unique_lock lock(mutex_);
    wake_.wait_until(lock, until, [this] { return waiting_.has_value() || closed_; });
    auto out = waiting_;
    waiting_.reset();
    return out;
  }
  [[nodiscard]] bool closed() const {
    const std::lock_guard lock(mutex_);
    return closed_ && !waiting_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<std::pair<std::size_t, Clock::time_point>> waiting_;
  bool closed_ = false;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

struct Replay {
  const Dataset& dataset;
  const std::vector<RobotFrame>& frames;  ///< loaded, stamps from 0
  const ConsoleBenchOptions& options;
  bool full = true;     ///< false: the pass-through console
  bool tissue = false;  ///< the console's tissue depth on
  bool warp = false;    ///< a moving endoscope's predicted view, every display warped
};

/// The bench's ECM: at home in every frame, its camera commanded away (ConsoleBenchOptions::
/// view_warp).
constexpr kinematics::EcmJoints kBenchEcmHome{0.0, 0.0, 0.05, 0.0};
constexpr kinematics::EcmJoints kBenchEcmCommanded{5.0 * std::numbers::pi / 180.0,
                                                   3.0 * std::numbers::pi / 180.0, 0.055, 0.0};

console::ConsoleConfig benchConsoleConfig(const Replay& r) {
  console::ConsoleConfig config;
  config.arms = consoleArms(r.dataset.world);
  config.rig = r.dataset.world.rig_calibrated;
  console::ConsoleOptions& o = config.options;
  o.delay_s = 0.0;  // the frames arrive when they were taken: the replay is the link
  o.prediction = r.full;
  o.tracking = r.full && r.options.tracking;
  o.tracking_eyes = r.options.eyes;
  o.asynchronous_tracking = true;
  o.tracking_rate_hz = r.options.tracking_rate_hz;
  o.tissue.enabled = r.tissue;
  if (r.warp) {
    Pose T_tip_cam = Pose::Identity();
    T_tip_cam.translation().x() = -0.5 * config.rig.T_right_left.translation().norm();
    config.ecm =
        console::ConsoleEcm{kinematics::builtinEcm("ECM-Classic"), T_tip_cam, kBenchEcmHome};
  }
  return config;
}

ConsoleReplayTiming replay(const Replay& r) {
  render::GlContext context(
      {.width = 2 * r.dataset.world.rig.left.width, .height = r.dataset.world.rig.left.height});
  console::Console console(benchConsoleConfig(r));
  RecordedCommands commands(r.dataset.commands);
  const TimeNs control_period = teleop::secondsToNs(1.0 / r.dataset.control_rate_hz);
  const TimeNs warmup = teleop::secondsToNs(r.options.warmup_s);

  ArrivalSlot slot;
  std::vector<bool> skipped(r.frames.size(), false);
  const Clock::time_point start = Clock::now() + std::chrono::milliseconds(100);
  std::thread link([&] {
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
      std::this_thread::sleep_until(start + std::chrono::nanoseconds(r.frames[i].stamp));
      // The slot holds one frame: the one this replaces is the one before.
      if (slot.put(i, Clock::now())) skipped[i - 1] = true;
    }
    slot.close();
  });
  const auto since_start = [&] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count();
  };
  std::vector<double> latency_ms;
  std::vector<double> tissue_ms;
  std::vector<double> warp_ms;
  if (r.warp) (void)console.camera(kBenchEcmCommanded, 0);
  std::vector<bool> displayed(r.frames.size(), false);
  std::optional<std::uint64_t> tracked_at_warmup;
  TimeNs next_command = 0;
  try {
    while (!slot.closed()) {
      const TimeNs now = std::max<TimeNs>(0, since_start());
      if (now >= next_command) {
        ConsoleCommand c = commands.at(now);
        sendThrough(console, c);
        next_command = (now / control_period + 1) * control_period;
      }
      const auto arrived = slot.take(start + std::chrono::nanoseconds(next_command));
      if (!arrived) continue;
      const auto [i, at] = *arrived;
      const TimeNs t = since_start();
      console::DelayedFrame frame = r.frames[i];
      if (r.warp) frame.q_ecm = kBenchEcmHome;
      if (console.receive(frame, t) != console::FrameRejection::kNone) continue;
      const console::DisplayRecord& shown = console.display(t);
      if (r.tissue && r.frames[i].stamp >= warmup) tissue_ms.push_back(1e3 * shown.tissue_time_s);
      if (r.warp && r.frames[i].stamp >= warmup) warp_ms.push_back(1e3 * shown.camera.warp_time_s);
      // On the surgeon's displays: both eyes side by side into a window's framebuffer (rows
      // bottom-up), as sarpd_console's windows show them; then, for the ROS topics, read back.
      console.renderer().present(render::OutputLayout::kSideBySide, context.defaultFramebuffer(),
                                 2 * r.dataset.world.rig.left.width,
                                 r.dataset.world.rig.left.height, true);
      render::StereoArRenderer::finish();
      if (r.options.readback) {
        (void)console.readEye(render::Eye::kLeft);
        (void)console.readEye(render::Eye::kRight);
      }
      displayed[i] = true;
      if (r.frames[i].stamp >= warmup)
        latency_ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - at).count());
      if (!tracked_at_warmup && r.frames[i].stamp >= warmup && console.tracker())
        tracked_at_warmup = console.tracker()->frames_tracked;
      (void)console.takeEvents();
    }
  } catch (...) {
    slot.close();
    link.join();
    throw;
  }
  link.join();
  console.finishTracking();

  ConsoleReplayTiming out;
  const double timed_s =
      teleop::nsToSeconds(r.frames.back().stamp - warmup) + 1.0 / r.dataset.frame_rate_hz;
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    if (r.frames[i].stamp < warmup) continue;
    ++out.frames;
    out.displayed += displayed[i] ? 1 : 0;
    out.skipped += skipped[i] ? 1 : 0;
  }
  out.display_fps = static_cast<double>(out.displayed) / timed_s;
  out.latency_ms_p50 = percentile(latency_ms, 0.5);
  out.latency_ms_p95 = percentile(latency_ms, 0.95);
  out.tissue_ms_p50 = percentile(tissue_ms, 0.5);
  out.tissue_ms_p95 = percentile(tissue_ms, 0.95);
  out.warp_ms_p50 = percentile(warp_ms, 0.5);
  out.warp_ms_p95 = percentile(warp_ms, 0.95);
  if (const auto snapshot = console.tracker(); snapshot && tracked_at_warmup)
    out.track_hz = static_cast<double>(snapshot->frames_tracked - *tracked_at_warmup) / timed_s;
  return out;
}

}  // namespace

void ConsoleBenchOptions::validate() const {
  constexpr const char* kOptions = "ConsoleBenchOptions";
  if (!std::isfinite(duration_s) || duration_s < 0.0)
    throw Error::inOptions(kOptions, "duration_s",
                           fmt::format("must be finite and >= 0 (0: all), got {}", duration_s));
  if (!std::isfinite(warmup_s) || warmup_s < 0.0)
    throw Error::inOptions(kOptions, "warmup_s",
                           fmt::format("must be finite and >= 0, got {}", warmup_s));
  if (!std::isfinite(tracking_rate_hz) || tracking_rate_hz < 0.0)
    throw Error::inOptions(
        kOptions, "tracking_rate_hz",
        fmt::format("must be finite and >= 0 (0: every frame), got {}", tracking_rate_hz));
}

ConsoleBenchResult benchConsole(const Dataset& dataset, const ConsoleBenchOptions& options) {
  options.validate();
  // The frames, loaded beforehand: the replay times the console, not the disk.
  std::vector<RobotFrame> frames;
  const TimeNs first = dataset.frames.empty() ? 0 : dataset.frames.front().stamp;
  const TimeNs end = options.duration_s > 0.0 ? first + teleop::secondsToNs(options.duration_s)
                                              : std::numeric_limits<TimeNs>::max();
  for (const DatasetFrame& f : dataset.frames) {
    if (f.stamp > end) break;
    RobotFrame frame = loadFrame(dataset, f);
    frame.stamp -= first;
    frame.truth = {};  // the console's bench: nothing is scored
    frames.push_back(std::move(frame));
  }
  if (frames.empty() || teleop::nsToSeconds(frames.back().stamp) < options.warmup_s + 1.0)
    throw Error(fmt::format(
        "bench console: {}: {:.2f} s of frames to replay, the warm-up of {} s and one second "
        "timed need more",
        dataset.dir.string(), frames.empty() ? 0.0 : teleop::nsToSeconds(frames.back().stamp),
        options.warmup_s));
  ConsoleBenchResult out;
  out.width = dataset.world.rig.left.width;
  out.height = dataset.world.rig.left.height;
  out.frame_rate_hz = dataset.frame_rate_hz;
  out.duration_s = teleop::nsToSeconds(frames.back().stamp);
  out.passthrough = replay({dataset, frames, options, false});
  out.console = replay({dataset, frames, options, true});
  if (options.tissue_depth) out.with_tissue = replay({dataset, frames, options, true, true});
  if (options.view_warp) out.with_warp = replay({dataset, frames, options, true, true, true});
  return out;
}

}  // namespace sarpd::sim
