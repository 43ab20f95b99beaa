#pragma once

// The analysis of the user study (paper §IV, Table III, Fig. 7): per condition the mean and sample
// standard deviation of the weighted error and the completion time over the recorded (not
// practice) trials, and for every pair of conditions two-sided paired t-tests with the
// participants matched by name. docs/study.md describes the rules and the outputs.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <sarpd/study/statistics.hpp>
#include <sarpd/study/trial.hpp>

namespace sarpd::study {

struct AnalysisOptions {
  /// The conditions a trial may have, in the order of the tables and plots. The default is the
  /// paper's three, in Table III's order.
  std::vector<std::string> conditions{"no-sarpd-d0", "no-sarpd-d1", "sarpd-d1"};
  /// Human labels of conditions for tables and plots; a condition without one is shown by its id.
  std::map<std::string, std::string, std::less<>> labels{
      {"no-sarpd-d0", "No SARPD, d = 0 s"},
      {"no-sarpd-d1", "No SARPD, d = 1 s"},
      {"sarpd-d1", "SARPD, d = 1 s"},
  };
  /// The trials' file, for messages ("<file_name>:<line>: ...").
  std::string file_name = "trials.csv";

  /// sarpd::Error naming the field: no conditions, an empty or repeated condition.
  void validate() const;
  /// The condition's label, or the id itself.
  [[nodiscard]] std::string label(std::string_view condition) const;
};

/// One recorded trial's result.
struct TrialResult {
  std::string participant;
  std::string condition;
  int trial = 1;
  int line = 0;  ///< in the trials CSV; 0 when not from a file
  int weighted_error = 0;
  double completion_s = 0;
};

struct MeanSd {
  double mean = 0;
  double sd = 0;  ///< sample standard deviation (n - 1)
};

/// Table III's row of one condition.
struct ConditionSummary {
  std::string condition;
  std::string label;
  std::size_t n = 0;  ///< recorded trials (one per participant)
  MeanSd weighted_error;
  MeanSd completion_s;
  /// The values behind the row, in StudyAnalysis::participants' order (the box plots' data).
  std::vector<double> weighted_errors;
  std::vector<double> completion_times_s;
};

/// Two conditions compared: paired t-tests of a against b (differences a - b).
struct PairComparison {
  std::string condition_a;
  std::string condition_b;
  PairedTTest weighted_error;
  PairedTTest completion_s;
  /// (mean time of b - mean time of a) / mean time of a: -0.19 is the paper's "decreases the time
  /// to complete task by 19%" from no-sarpd-d1 to sarpd-d1.
  double completion_relative_change = 0;
};

struct StudyAnalysis {
  std::vector<std::string> participants;  ///< in the order of their first line
  std::vector<TrialResult> trials;        ///< recorded trials, in file order
  /// The conditions with recorded trials, in the options' order.
  std::vector<ConditionSummary> conditions;
  /// Every pair (i < j) of `conditions`, in that order.
  std::vector<PairComparison> pairs;
};

/// The analysis of the trials. Practice trials are skipped. sarpd::Error "<file>:<line>: ..."
/// for a condition not in options.conditions (practice rows included), two recorded trials of one
/// participant in one condition (naming both lines), a participant without a recorded trial in
/// every condition that has recorded trials (at the participant's first line), and fewer than 2
/// participants with recorded trials.
[[nodiscard]] StudyAnalysis analyzeTrials(const std::vector<Trial>& trials,
                                          const AnalysisOptions& options = {});

/// Writes DIR/summary.md, DIR/stats.json, DIR/weighted_error.png and DIR/completion_time.png
/// (docs/study.md), creating DIR when missing; sarpd::Error naming the file on failure.
void writeStudyOutputs(const StudyAnalysis& analysis, const std::filesystem::path& dir);

/// DIR/summary.md's text.
[[nodiscard]] std::string studySummaryMarkdown(const StudyAnalysis& analysis);

}  // namespace sarpd::study
