#pragma once

// One trial of the peg-transfer user study (paper §III-D): who, under which condition, how long
// it took and which errors of Table I happened. Plain data: the trials CSV (trials_csv.hpp)
// stores it, the viewer records it, `sarpd study analyze` reads it.

#include <string>

#include <sarpd/study/error_kind.hpp>

namespace sarpd::study {

struct Trial {
  std::string participant;  ///< a name or code; never empty in a file
  std::string condition;    ///< e.g. "sarpd-d1" (analysis.hpp lists the paper's three)
  int trial = 1;            ///< 1-based number of the run within participant and condition
  bool practice = false;    ///< practice runs (the paper's two before each recording) are kept
                            ///< in the file but left out of the analysis
  double completion_s = 0;  ///< time to complete the task, s
  ErrorCounts errors{};     ///< how many errors of each kind, indexed by index(kind)
  std::string started_utc;  ///< ISO-8601 text, e.g. "2026-12-20T14:03:12Z"; may be empty
  /// The 1-based line of the trials CSV the trial was read from, for messages; 0 when the trial
  /// did not come from a file.
  int line = 0;
};

/// Table I's weighted error of the trial's counts.
[[nodiscard]] inline int weightedError(const Trial& trial) {
  return weightedError(trial.errors);
}

}  // namespace sarpd::study
