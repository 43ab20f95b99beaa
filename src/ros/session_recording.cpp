#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/session_recording.hpp>

namespace sarpd::ros1 {

namespace {

sim::RobotFrame robotFrame(const AssembledFrame& f, TimeNs t0, std::uint64_t index) {
  sim::RobotFrame out;
  out.index = index;
  out.stamp = f.stamp - t0;
  out.left = f.left;
  out.right = f.right;
  out.q = f.q;
  out.jaw = f.jaw;
  return out;  // no FrameTruth: a real robot's frame
}

FrameAssemblerOptions assemblerOptions(std::size_t arms, std::size_t max_images) {
  FrameAssemblerOptions o;
  o.arms = arms;
  o.max_images = max_images;
  return o;
}

}  // namespace

void SessionRecordingOptions::validate() const {
  constexpr const char* kOptions = "SessionRecordingOptions";
  if (!(recorded_delay_s >= 0.0 && recorded_delay_s <= 60.0))
    throw Error::inOptions(kOptions, "recorded_delay_s",
                           fmt::format("must be in [0, 60] s, got {}", recorded_delay_s));
  if (!(frame_rate_hz > 0.0 && frame_rate_hz <= 240.0))
    throw Error::inOptions(kOptions, "frame_rate_hz",
                           fmt::format("must be in (0, 240] Hz, got {}", frame_rate_hz));
  if (!(control_rate_hz > 0.0 && control_rate_hz <= 10000.0))
    throw Error::inOptions(kOptions, "control_rate_hz",
                           fmt::format("must be in (0, 10000] Hz, got {}", control_rate_hz));
  if (max_images < 1) throw Error::inOptions(kOptions, "max_images", "must be at least 1");
  writer.validate();
}

SessionRecording::SessionRecording(std::filesystem::path out, sim::WorldSetup world,
                                   SessionRecordingOptions options)
    : out_(std::move(out)),
      world_(std::move(world)),
      options_(std::move(options)),
      assembler_(assemblerOptions(world_.arms.size(), options_.max_images)),
      base_frames_(world_.arms.size()),
      targets_(world_.arms.size()),
      jaws_(world_.arms.size()) {
  options_.validate();
  writer_thread_ = std::thread([this] { write(); });
}

SessionRecording::~SessionRecording() {
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_one();
  if (writer_thread_.joinable()) writer_thread_.join();
}

void SessionRecording::addServo(std::size_t arm, TimeNs stamp, const Pose& T_frame_tip) {
  teleop::SlaveTarget t;
  t.stamp = stamp;
  t.T_base_tip = T_frame_tip;
  targets_.at(arm) = t;
  if (arm != 0) return;
  sim::ConsoleCommand c;
  c.stamp = stamp;
  for (std::size_t b = 0; b < targets_.size(); ++b) {
    if (!targets_[b] || !jaws_[b]) return;
    teleop::SlaveTarget target = *targets_[b];
    target.jaw = *jaws_[b];
    c.targets.push_back(target);
  }
  if (!commands_.empty() && c.stamp <= commands_.back().stamp) return;
  commands_.push_back(std::move(c));
}

void SessionRecording::addServoJaw(std::size_t arm, double jaw) {
  jaws_.at(arm) = jaw;
}

std::string SessionRecording::poll() {
  FrameAssembler::Taken taken = assembler_.take();
  if (taken.frame) {
    ++taken_;
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(std::move(*taken.frame));
    }
    ready_.notify_one();
  }
  return taken.problem;
}

void SessionRecording::write() {
  const sim::DatasetInfo info{.scenario = sim::kRecordedScenario,
                              .seed = 0,
                              .frame_rate_hz = options_.frame_rate_hz,
                              .control_rate_hz = options_.control_rate_hz,
                              .handeye_error_mm = 0.0,
                              .handeye_error_deg = 0.0,
                              .ground_truth = false};
  try {
    for (;;) {
      AssembledFrame f;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [this] { return closed_ || !queue_.empty(); });
        if (queue_.empty()) return;
        f = std::move(queue_.front());
        queue_.pop_front();
      }
      if (!writer_) {
        // The first frame: its joints are the arms' start, and the rest frame.
        t0_ = f.stamp;
        for (std::size_t a = 0; a < world_.arms.size(); ++a) {
          world_.arms[a].q0 = f.q[a];
          world_.arms[a].jaw0 = f.jaw[a];
        }
        writer_.emplace(out_, info, world_, options_.writer);
        writer_->addRestFrame(robotFrame(f, *t0_, 0));
        continue;
      }
      const sim::RobotFrame frame = robotFrame(f, *t0_, ++written_);
      duration_ = frame.stamp;
      writer_->addFrame(frame);
    }
  } catch (...) {
    const std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    queue_.clear();
  }
}

SessionRecordingSummary SessionRecording::finish() {
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_one();
  writer_thread_.join();
  if (error_) std::rethrow_exception(error_);
  if (!writer_ || written_ == 0)
    throw Error(fmt::format("{} frames heard, a dataset needs two: nothing written to {}", taken_,
                            out_.string()));
  // Commands in dataset time (executed recorded_delay_s after they were sent) and in each arm's
  // kinematic base.
  const TimeNs shift = teleop::secondsToNs(options_.recorded_delay_s) - *t0_;
  std::vector<Pose> T_base_frame;
  for (const BaseFrameEstimate& b : base_frames_)
    T_base_frame.push_back(b.T_frame_base() ? b.T_frame_base()->inverse() : Pose::Identity());
  std::uint64_t kept = 0;
  for (sim::ConsoleCommand& c : commands_) {
    c.stamp += shift;
    if (c.stamp < 0 || c.stamp > duration_) continue;  // executed before or after the frames
    for (std::size_t a = 0; a < c.targets.size(); ++a) {
      c.targets[a].stamp = c.stamp;
      c.targets[a].T_base_tip = T_base_frame[a] * c.targets[a].T_base_tip;
    }
    writer_->addCommand(c);
    ++kept;
  }
  if (kept == 0)
    throw Error(fmt::format(
        "no command on /<arm>/servo_cp with /<arm>/jaw/servo_jp for all {} arms while the "
        "frames came: nothing written to {}",
        world_.arms.size(), out_.string()));
  SessionRecordingSummary out;
  out.dir = writer_->finish(duration_);
  out.frames = written_ + 1;
  out.commands = kept;
  out.frames_skipped = assembler_.framesDropped();
  out.image_bytes = writer_->imageBytes();
  return out;
}

}  // namespace sarpd::ros1
