#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::teleop {

TimeNs secondsToNs(double seconds) {
  // 2^63 ns is exactly representable; anything at or beyond it (or NaN) has no TimeNs.
  constexpr double kLimitNs = 9223372036854775808.0;
  const double ns = std::round(seconds * 1e9);
  if (!std::isfinite(ns) || ns >= kLimitNs || ns < -kLimitNs) {
    throw Error(fmt::format(
        "secondsToNs: {} s is not a finite time that fits in 64-bit nanoseconds (±292 years)",
        seconds));
  }
  return static_cast<TimeNs>(ns);
}

double nsToSeconds(TimeNs ns) {
  // One rounding (int -> double is exact below 2^53) and one correctly rounded division.
  return static_cast<double>(ns) / 1e9;
}

TimeNs SimulatedClock::advance(TimeNs dt) {
  if (dt < 0) {
    throw Error(
        fmt::format("SimulatedClock::advance: dt = {} ns is negative; time never goes back", dt));
  }
  TimeNs current = now_.load(std::memory_order_acquire);
  for (;;) {
    if (current > std::numeric_limits<TimeNs>::max() - dt) {
      throw Error(
          fmt::format("SimulatedClock::advance: {} ns + {} ns overflows 64-bit time", current, dt));
    }
    // Compare-and-swap, so that concurrent writers can never move the clock backwards.
    if (now_.compare_exchange_weak(current, current + dt, std::memory_order_acq_rel,
                                   std::memory_order_acquire)) {
      return current + dt;
    }
  }
}

void SimulatedClock::set(TimeNs t) {
  TimeNs current = now_.load(std::memory_order_acquire);
  for (;;) {
    if (t < current) {
      throw Error(fmt::format(
          "SimulatedClock::set: {} ns is before the current time {} ns; time never goes back", t,
          current));
    }
    if (now_.compare_exchange_weak(current, t, std::memory_order_acq_rel,
                                   std::memory_order_acquire)) {
      return;
    }
  }
}

}  // namespace sarpd::teleop
