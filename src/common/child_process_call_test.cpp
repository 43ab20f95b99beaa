// callInChildProcess: each way the child's work can end is told apart, a crash or an endless
// loop ends the child only, and nothing the work changes reaches the caller.

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include <sarpd/common/child_process_call.hpp>
#include <sarpd/common/error.hpp>

namespace sarpd {
namespace {

TEST(ChildProcessCall, WorkThatReturnsIsReturned) {
  const ChildCallResult result = callInChildProcess([] {}, 10.0);
  EXPECT_EQ(result.status, ChildCallStatus::kReturned);
  EXPECT_EQ(result.message, "");
}

TEST(ChildProcessCall, AnExceptionsMessageComesBack) {
  const ChildCallResult result =
      callInChildProcess([] { throw Error("the file is not a calibration"); }, 10.0);
  EXPECT_EQ(result.status, ChildCallStatus::kThrew);
  EXPECT_EQ(result.message, "the file is not a calibration");
  // A long message crosses the pipe whole (more than one read's buffer).
  const std::string long_message(100000, 'x');
  EXPECT_EQ(callInChildProcess([&] { throw Error(long_message); }, 10.0).message, long_message);
}

TEST(ChildProcessCall, ASignalOrAnExitIsACrashNamedByHowTheChildEnded) {
  const ChildCallResult segv = callInChildProcess([] { std::raise(SIGSEGV); }, 10.0);
  EXPECT_EQ(segv.status, ChildCallStatus::kCrashed);
  EXPECT_EQ(segv.message, "killed by signal 11 (SIGSEGV)");
  const ChildCallResult abort = callInChildProcess([] { std::abort(); }, 10.0);
  EXPECT_EQ(abort.status, ChildCallStatus::kCrashed);
  EXPECT_EQ(abort.message, "killed by signal 6 (SIGABRT)");
  const ChildCallResult exited = callInChildProcess([] { ::_exit(3); }, 10.0);
  EXPECT_EQ(exited.status, ChildCallStatus::kCrashed);
  EXPECT_EQ(exited.message, "exited with status 3 before it reported");
}

TEST(ChildProcessCall, AnEndlessLoopIsKilledAtTheTimeLimit) {
  const auto start = std::chrono::steady_clock::now();
  const ChildCallResult result = callInChildProcess(
      [] {
        for (;;)
          ::pause();  // never returns: the child waits for a signal that only SIGKILL brings
      },
      0.3);
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.status, ChildCallStatus::kTimedOut);
  EXPECT_EQ(result.message, "ran past 0.3 s");
  EXPECT_GE(waited_s, 0.3);
  EXPECT_LT(waited_s, 5.0);  // a bound on the wait, not a speed target: it must not hang
}

TEST(ChildProcessCall, WhatTheWorkChangesStaysInTheChild) {
  int value = 1;
  ASSERT_EQ(callInChildProcess([&] { value = 2; }, 10.0).status, ChildCallStatus::kReturned);
  EXPECT_EQ(value, 1);
}

TEST(ChildProcessCall, ATimeLimitThatIsNotPositiveIsRefusedByName) {
  for (const double limit : {0.0, -1.0}) {
    try {
      (void)callInChildProcess([] {}, limit);
      ADD_FAILURE() << "no error for time_limit_s " << limit;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("time_limit_s must be > 0"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace sarpd
