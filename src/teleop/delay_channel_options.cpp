#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::teleop {
namespace {

constexpr std::string_view kType = "DelayChannelOptions";

void checkDuration(std::string_view field, double seconds) {
  // Written so that NaN fails too (every comparison with NaN is false).
  if (!(std::isfinite(seconds) && seconds >= 0.0 && seconds <= DelayChannelOptions::kMaxSeconds)) {
    throw Error::inOptions(kType, field,
                           fmt::format("must be a finite number of seconds in [0, {}], got {}",
                                       DelayChannelOptions::kMaxSeconds, seconds));
  }
}

void checkProbability(std::string_view field, double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw Error::inOptions(kType, field, fmt::format("must be a probability in [0, 1], got {}", p));
  }
}

}  // namespace

void DelayChannelOptions::validate() const {
  checkDuration("delay_s", delay_s);
  checkDuration("jitter_s", jitter_s);
  checkProbability("loss_probability", loss_probability);
  checkProbability("duplicate_probability", duplicate_probability);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const LinkWindow& w = windows[i];
    const auto field = [i](std::string_view name) {
      return fmt::format("windows[{}].{}", i, name);
    };
    checkDuration(field("start_s"), w.start_s);
    checkDuration(field("end_s"), w.end_s);
    if (!(w.end_s > w.start_s)) {
      throw Error::inOptions(
          kType, field("end_s"),
          fmt::format("must be after start_s ({}): a window is [start_s, end_s), got {}", w.start_s,
                      w.end_s));
    }
    checkDuration(field("jitter_s"), w.jitter_s);
    checkProbability(field("loss_probability"), w.loss_probability);
    if (i == 0) continue;
    // The channel finds a message's window by binary search, which needs order and disjointness;
    // an overlap would also leave it ambiguous which conditions apply.
    const LinkWindow& previous = windows[i - 1];
    if (w.start_s < previous.start_s) {
      throw Error::inOptions(kType, field("start_s"),
                             fmt::format("windows must be sorted by start_s, but {} is before "
                                         "windows[{}].start_s ({})",
                                         w.start_s, i - 1, previous.start_s));
    }
    if (w.start_s < previous.end_s) {
      throw Error::inOptions(kType, field("start_s"),
                             fmt::format("must not be before windows[{}].end_s ({}): windows must "
                                         "not overlap, got {}",
                                         i - 1, previous.end_s, w.start_s));
    }
  }
}

}  // namespace sarpd::teleop
