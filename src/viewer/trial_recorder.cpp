#include <algorithm>
#include <chrono>
#include <ctime>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/study/trials_csv.hpp>
#include <sarpd/viewer/trial_recorder.hpp>

namespace sarpd::viewer {

namespace {

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", utc.tm_year + 1900, utc.tm_mon + 1,
                     utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec);
}

}  // namespace

TrialRecorder::TrialRecorder(std::filesystem::path csv) : csv_(std::move(csv)) {
  // A bad file is found now, not at the end of the first trial.
  std::error_code ec;
  if (!csv_.empty() && std::filesystem::exists(csv_, ec) &&
      std::filesystem::file_size(csv_, ec) > 0)
    in_file_ = study::readTrialsCsv(csv_);
}

void TrialRecorder::start(TimeNs t, const std::string& participant, const std::string& condition,
                          bool practice) {
  if (running_) throw Error("TrialRecorder: a trial is already running");
  if (participant.empty()) throw Error("TrialRecorder: the participant is empty");
  if (condition.empty()) throw Error("TrialRecorder: the condition is empty");
  const auto same = [&](const study::Trial& x) {
    return x.participant == participant && x.condition == condition;
  };
  study::Trial trial;
  trial.participant = participant;
  trial.condition = condition;
  trial.practice = practice;
  trial.trial = 1 + static_cast<int>(std::count_if(in_file_.begin(), in_file_.end(), same) +
                                     std::count_if(recorded_.begin(), recorded_.end(), same));
  trial.started_utc = utcNow();
  running_ = Running{std::move(trial), t};
}

void TrialRecorder::count(study::ErrorKind kind, TimeNs /*t*/) {
  if (running_) ++running_->trial.errors[study::index(kind)];
}

void TrialRecorder::adjust(study::ErrorKind kind, int delta) {
  if (!running_) return;
  int& n = running_->trial.errors[study::index(kind)];
  n = std::max(0, n + delta);
}

std::optional<study::Trial> TrialRecorder::stop(TimeNs t) {
  if (!running_) return std::nullopt;
  study::Trial trial = std::move(running_->trial);
  trial.completion_s = elapsedS(t);
  running_.reset();
  if (!csv_.empty()) study::appendTrialCsv(csv_, trial);
  recorded_.push_back(trial);
  return trial;
}

void TrialRecorder::abort() {
  running_.reset();
}

double TrialRecorder::elapsedS(TimeNs t) const {
  return running_ ? teleop::nsToSeconds(std::max<TimeNs>(0, t - running_->started)) : 0.0;
}

const study::ErrorCounts& TrialRecorder::counts() const {
  return running_ ? running_->trial.errors : idle_counts_;
}

}  // namespace sarpd::viewer
