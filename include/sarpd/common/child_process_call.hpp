#pragma once

// Running a piece of work in a child process (fork) with a time limit, so that a crash or an
// endless loop inside a library sarpd cannot fix (OpenCV 4.6's FileStorage parsers, which the
// fuzz targets keep finding both in) ends the child, not the program. Target: sarpd::common.

#include <functional>
#include <string>

namespace sarpd {

/// How the work in the child process ended.
enum class ChildCallStatus {
  kReturned,  ///< it returned
  kThrew,     ///< it threw; `message` is the exception's what()
  kCrashed,   ///< the child died before it could say (a signal, or an exit of its own)
  kTimedOut,  ///< it ran past the time limit and was killed
};

/// What callInChildProcess observed. `message`: the exception's text (kThrew) or how the child
/// ended ("killed by signal 11 (SIGSEGV)", "exited with status 1", "ran past 2.5 s").
struct ChildCallResult {
  ChildCallStatus status = ChildCallStatus::kReturned;
  std::string message;
};

/// Runs `work` in a forked child process and waits at most `time_limit_s` (> 0) for it. The
/// child's fatal-signal handlers are reset and its stderr goes to /dev/null, so a sanitizer or
/// libFuzzer handler inherited from the caller does not report the child's crash as the
/// caller's. Nothing `work` changes reaches the caller: it is for checking, not for computing.
/// The child is a copy of the calling thread only: `work` must not need other threads or take
/// locks they might hold (a parser on a file is fine). Throws sarpd::Error when no child process
/// can be started or `time_limit_s` is not positive.
[[nodiscard]] ChildCallResult callInChildProcess(const std::function<void()>& work,
                                                 double time_limit_s);

}  // namespace sarpd
