#pragma once

// One study trial at a time (paper §III-D): started and stopped by the person running the study
// (or stopped by the task's completion), counting the task's errors per Table I as the simulator
// detects them, with manual corrections for what an observer sees differently; each stopped
// trial is appended to the trials CSV (study/trials_csv.hpp) that `sarpd study analyze` reads.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sarpd/study/error_kind.hpp>
#include <sarpd/study/trial.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::viewer {

using teleop::TimeNs;

class TrialRecorder {
 public:
  /// `csv`: where trials go (created with its header when missing); empty: kept in memory only.
  explicit TrialRecorder(std::filesystem::path csv);

  /// Starts a trial at t; throws sarpd::Error when one is running or the participant or
  /// condition is empty. The trial's number is one more than the trials of this participant and
  /// condition already in the CSV or recorded here.
  void start(TimeNs t, const std::string& participant, const std::string& condition, bool practice);
  /// Counts an error of the running trial (nothing when none runs).
  void count(study::ErrorKind kind, TimeNs t);
  /// An observer's correction: the count changes by delta, never below 0.
  void adjust(study::ErrorKind kind, int delta);
  /// Ends the running trial at t, appends it to the CSV and returns it; nothing when none runs.
  std::optional<study::Trial> stop(TimeNs t);
  /// Throws the trial away (nothing written).
  void abort();

  [[nodiscard]] bool recording() const { return running_.has_value(); }
  [[nodiscard]] double elapsedS(TimeNs t) const;
  [[nodiscard]] const study::ErrorCounts& counts() const;
  [[nodiscard]] const std::vector<study::Trial>& recorded() const { return recorded_; }
  [[nodiscard]] const std::filesystem::path& csv() const { return csv_; }

 private:
  struct Running {
    study::Trial trial;
    TimeNs started = 0;
  };
  std::filesystem::path csv_;
  std::optional<Running> running_;
  std::vector<study::Trial> recorded_;
  std::vector<study::Trial> in_file_;  ///< what the CSV held at construction
  study::ErrorCounts idle_counts_{};
};

}  // namespace sarpd::viewer
