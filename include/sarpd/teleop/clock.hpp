#pragma once

// Time in sarpd: every stamp is a signed 64-bit count of nanoseconds (docs/architecture.md), so
// that delays and steps add up exactly, with no floating-point drift over a long run. Seconds
// (double) appear only in options and at file boundaries, converted with secondsToNs / nsToSeconds.
//
// A Clock says what time it is now. The simulator and the tests use SimulatedClock (lock-step:
// time moves only when told to, so a run is deterministic); the real-time pipeline uses WallClock.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace sarpd::teleop {

/// Nanoseconds. Signed, so that differences are plain subtraction.
using TimeNs = std::int64_t;

/// Seconds -> nanoseconds, rounded to the nearest integer (ties away from zero).
/// Throws sarpd::Error when `seconds` is not finite or does not fit in TimeNs (about ±292 years);
/// it is meant for configuration values, which are validated before use anyway.
[[nodiscard]] TimeNs secondsToNs(double seconds);

/// Nanoseconds -> seconds: the double nearest to ns / 1e9 (exactly so for |ns| < 2^53, 104 days).
[[nodiscard]] double nsToSeconds(TimeNs ns);

/// The time source every time-dependent component reads. now() must be safe to call from any
/// thread at any time, and never go backwards.
class Clock {
 public:
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  virtual ~Clock() = default;

  [[nodiscard]] virtual TimeNs now() const = 0;
};

/// Lock-step time: starts at `start`, moves only through advance() and set(), never backwards.
/// now() is a lock-free atomic read, so any number of threads may read while one thread (or
/// several) moves the clock; a reader that sees time t also sees what the writer did before
/// moving the clock to t (acquire/release).
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(TimeNs start = 0) : now_(start) {}

  [[nodiscard]] TimeNs now() const override { return now_.load(std::memory_order_acquire); }

  /// Moves the clock forward by dt >= 0 and returns the new time. Throws sarpd::Error (time left
  /// unchanged) when dt < 0 or the result would overflow TimeNs.
  TimeNs advance(TimeNs dt);

  /// Sets the clock to t >= now(). Throws sarpd::Error (time left unchanged) when t < now():
  /// lock-step time never goes backwards. Setting the current time again is allowed.
  void set(TimeNs t);

 private:
  std::atomic<TimeNs> now_;
};

/// Real time from std::chrono::steady_clock (monotonic, unaffected by changes to the system
/// date). now() is the time elapsed since the clock's origin: by default the moment the WallClock
/// was constructed, so a run starts near 0 like a SimulatedClock does. Components that must
/// agree on time share one WallClock (by reference) or are built with the same origin.
class WallClock final : public Clock {
 public:
  using Origin = std::chrono::steady_clock::time_point;

  WallClock() : origin_(std::chrono::steady_clock::now()) {}
  explicit WallClock(Origin origin) : origin_(origin) {}

  [[nodiscard]] TimeNs now() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() -
                                                                origin_)
        .count();
  }

  /// The steady_clock instant at which now() is 0.
  [[nodiscard]] Origin origin() const { return origin_; }

 private:
  Origin origin_;
};

}  // namespace sarpd::teleop
