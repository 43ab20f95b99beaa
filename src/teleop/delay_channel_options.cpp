#include <cmath>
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
}

}  // namespace sarpd::teleop
