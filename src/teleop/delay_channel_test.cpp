#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/delay_channel.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::teleop {
namespace {

constexpr TimeNs kMs = 1'000'000;

// The tests' own seconds -> nanoseconds, so that bounds do not come from the code under test.
TimeNs referenceNs(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

// ---------------------------------------------------------------------------------------------
// Options

TEST(DelayChannelOptions, DefaultsArePaperValues) {
  const DelayChannelOptions o;
  EXPECT_EQ(o.delay_s, 0.5);  // d/2 of the paper's 1 s round trip
  EXPECT_EQ(o.jitter_s, 0.0);
  EXPECT_EQ(o.loss_probability, 0.0);
  EXPECT_FALSE(o.allow_reordering);
  EXPECT_EQ(o.duplicate_probability, 0.0);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_TRUE(o.windows.empty());
  EXPECT_NO_THROW(o.validate());
  const DelayChannel<int> channel;
  EXPECT_EQ(channel.delayNs(), 500'000'000);
  EXPECT_EQ(channel.jitterNs(), 0);
}

struct BadOption {
  std::string field;
  std::function<void(DelayChannelOptions&)> spoil;
};

/// validate() and the constructor both refuse `o`, naming "DelayChannelOptions.<field>:" (and
/// `also`, when given).
void expectRejected(const DelayChannelOptions& o, const std::string& field,
                    const std::string& also = "") {
  const std::string expected = "DelayChannelOptions." + field + ":";
  for (const bool construct : {false, true}) {
    const std::string error = testing::errorOf([&] {
      if (construct) {
        const DelayChannel<int> channel(o);
      } else {
        o.validate();
      }
    });
    ASSERT_FALSE(error.empty()) << (construct ? "the constructor" : "validate()")
                                << " accepted a bad " << field;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
    EXPECT_NE(error.find(also), std::string::npos) << error;
  }
}

TEST(DelayChannelOptions, EachBadFieldIsRejectedByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<BadOption> cases;
  for (const double bad : {-1e-9, -0.5, nan, inf, -inf, 2e6}) {
    cases.push_back({"delay_s", [bad](DelayChannelOptions& o) { o.delay_s = bad; }});
    cases.push_back({"jitter_s", [bad](DelayChannelOptions& o) { o.jitter_s = bad; }});
  }
  for (const double bad : {-0.01, 1.0000001, 2.0, nan, inf, -inf}) {
    cases.push_back(
        {"loss_probability", [bad](DelayChannelOptions& o) { o.loss_probability = bad; }});
    cases.push_back({"duplicate_probability",
                     [bad](DelayChannelOptions& o) { o.duplicate_probability = bad; }});
  }
  for (const BadOption& c : cases) {
    DelayChannelOptions o;
    c.spoil(o);
    expectRejected(o, c.field);
  }
}

TEST(DelayChannelOptions, BoundaryValuesAreAccepted) {
  DelayChannelOptions o;
  o.delay_s = 0.0;
  o.jitter_s = 0.0;
  o.loss_probability = 1.0;
  o.duplicate_probability = 1.0;
  EXPECT_NO_THROW(o.validate());
  o.delay_s = DelayChannelOptions::kMaxSeconds;
  o.jitter_s = DelayChannelOptions::kMaxSeconds;
  o.loss_probability = 0.0;
  o.duplicate_probability = 0.0;
  EXPECT_NO_THROW(o.validate());
  const DelayChannel<int> channel(o);
  EXPECT_EQ(channel.delayNs(), 1'000'000'000'000'000);
}

/// Two valid windows, [1, 2) and [3, 4), for the window-field cases to spoil.
DelayChannelOptions twoWindows() {
  DelayChannelOptions o;
  o.windows = {LinkWindow{.start_s = 1.0, .end_s = 2.0, .jitter_s = 0.1},
               LinkWindow{.start_s = 3.0, .end_s = 4.0, .outage = true}};
  return o;
}

TEST(DelayChannelOptions, EachBadWindowFieldIsRejectedByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct WindowCase {
    std::string field;  // the expected "windows[i].<field>"
    std::function<void(DelayChannelOptions&)> spoil;
    std::string also = {};  // more text the message must contain, if any
  };
  std::vector<WindowCase> cases;
  for (const std::size_t i : {std::size_t{0}, std::size_t{1}}) {
    const std::string w = "windows[" + std::to_string(i) + "].";
    for (const double bad : {-1e-9, -0.5, nan, inf, -inf, 2e6}) {
      cases.push_back(
          {w + "start_s", [i, bad](DelayChannelOptions& o) { o.windows[i].start_s = bad; }});
      cases.push_back(
          {w + "jitter_s", [i, bad](DelayChannelOptions& o) { o.windows[i].jitter_s = bad; }});
    }
    for (const double bad : {-1.0, nan, inf, -inf, 2e6}) {
      cases.push_back(
          {w + "end_s", [i, bad](DelayChannelOptions& o) { o.windows[i].end_s = bad; }});
    }
    // Empty and inverted windows.
    cases.push_back({w + "end_s",
                     [i](DelayChannelOptions& o) { o.windows[i].end_s = o.windows[i].start_s; },
                     "start_s"});
    cases.push_back(
        {w + "end_s",
         [i](DelayChannelOptions& o) { o.windows[i].end_s = o.windows[i].start_s - 0.5; },
         "start_s"});
    for (const double bad : {-0.01, 1.0000001, 2.0, nan, inf, -inf}) {
      cases.push_back({w + "loss_probability",
                       [i, bad](DelayChannelOptions& o) { o.windows[i].loss_probability = bad; }});
    }
  }
  // Overlapping: windows[1] starts inside windows[0].
  cases.push_back({"windows[1].start_s", [](DelayChannelOptions& o) { o.windows[1].start_s = 1.5; },
                   "windows[0].end_s"});
  // Not sorted: windows[1] is wholly before windows[0].
  cases.push_back({"windows[1].start_s",
                   [](DelayChannelOptions& o) {
                     o.windows[1].start_s = 0.2;
                     o.windows[1].end_s = 0.5;
                   },
                   "sorted"});
  // The index is the offending window's, further down the list too.
  cases.push_back({"windows[2].start_s",
                   [](DelayChannelOptions& o) {
                     o.windows.push_back(LinkWindow{.start_s = 3.999, .end_s = 5.0});
                   },
                   "windows[1].end_s"});
  for (const WindowCase& c : cases) {
    DelayChannelOptions o = twoWindows();
    ASSERT_NO_THROW(o.validate());
    c.spoil(o);
    expectRejected(o, c.field, c.also);
  }
}

TEST(DelayChannelOptions, BoundaryWindowsAreAccepted) {
  DelayChannelOptions o;
  constexpr double kMax = DelayChannelOptions::kMaxSeconds;
  o.windows = {LinkWindow{.start_s = 0.0, .end_s = 1.0, .loss_probability = 1.0},
               // Adjacent: starts exactly where the previous one ends.
               LinkWindow{.start_s = 1.0, .end_s = 2.0, .outage = true, .jitter_s = kMax},
               LinkWindow{.start_s = kMax - 1.0, .end_s = kMax, .allow_reordering = true}};
  EXPECT_NO_THROW(o.validate());
  EXPECT_NO_THROW(const DelayChannel<int> channel(o));
}

TEST(DelayChannelOptions, DuplicatesNeedACopyablePayload) {
  DelayChannelOptions o;
  o.duplicate_probability = 0.1;
  try {
    const DelayChannel<std::unique_ptr<int>> channel(o);
    FAIL() << "accepted duplicates of a move-only payload";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("DelayChannelOptions.duplicate_probability"),
              std::string::npos)
        << e.what();
  }
  // Without duplicates a move-only payload travels fine.
  DelayChannel<std::unique_ptr<int>> channel(DelayChannelOptions{.delay_s = 0.001});
  EXPECT_EQ(channel.send(std::make_unique<int>(5), 0, 0), SendStatus::kQueued);
  auto out = channel.receive(kMs);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_NE(out[0].payload, nullptr);
  EXPECT_EQ(*out[0].payload, 5);
}

// ---------------------------------------------------------------------------------------------
// Lock-step, constant delay

struct LockStepCase {
  double delay_s;
  TimeNs step_ns;
  int expected_steps;  // worked out by hand: the first step at or after the delay
};

class LockStep : public ::testing::TestWithParam<LockStepCase> {};

TEST_P(LockStep, MessageNArrivesExactlyAtStepNPlusDelaySteps) {
  const LockStepCase c = GetParam();
  DelayChannel<std::string> channel(DelayChannelOptions{.delay_s = c.delay_s});
  SimulatedClock clock(0);
  constexpr int kMessages = 5000;
  int received = 0;
  for (int step = 0; step < kMessages + c.expected_steps + 2; ++step) {
    if (step > 0) clock.advance(c.step_ns);
    if (step < kMessages) {
      // The sender's stamp is its own time (here 3 ms before sending), not the channel's.
      const TimeNs stamp = clock.now() - 3 * kMs;
      ASSERT_EQ(channel.send("m" + std::to_string(step), stamp, clock), SendStatus::kQueued);
    }
    const auto out = channel.receive(clock);
    const int n = step - c.expected_steps;  // the only message due at this step
    if (n < 0 || n >= kMessages) {
      ASSERT_TRUE(out.empty()) << "step " << step;
      continue;
    }
    ASSERT_EQ(out.size(), 1u) << "step " << step;
    const Envelope<std::string>& e = out[0];
    EXPECT_EQ(e.payload, "m" + std::to_string(n));
    EXPECT_EQ(e.sequence, static_cast<std::uint64_t>(n));
    EXPECT_EQ(e.sent_at, n * c.step_ns);
    EXPECT_EQ(e.sender_stamp, n * c.step_ns - 3 * kMs);
    EXPECT_EQ(e.deliver_at, n * c.step_ns + referenceNs(c.delay_s));
    EXPECT_FALSE(e.duplicate);
    ++received;
  }
  EXPECT_EQ(received, kMessages);
  EXPECT_EQ(channel.inFlight(), 0u);
  const DelayChannelStats s = channel.stats();
  EXPECT_EQ(s.sent, static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(s.delivered, static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(s.lost, 0u);
  EXPECT_EQ(s.duplicated, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    DelayChannel, LockStep,
    // expected_steps by hand: the first whole number of steps reaching the delay.
    ::testing::Values(LockStepCase{0.5, kMs, 500},          // the paper's d/2 at 1 kHz
                      LockStepCase{0.0, kMs, 0},            // zero delay: the same step
                      LockStepCase{0.25, kMs, 250},         //
                      LockStepCase{0.5, 4 * kMs, 125},      //
                      LockStepCase{0.0125, kMs, 13},        // 12.5 steps: due at step 13
                      LockStepCase{0.5, 16'666'667, 30},    // 60 Hz: 29 steps are 16.7 ms short
                      LockStepCase{0.001, 1'000'000, 1}));  // 1 ms is not exact in binary

TEST(DelayChannel, NotDueOneNanosecondEarly) {
  DelayChannel<int> channel(DelayChannelOptions{.delay_s = 0.5});
  EXPECT_FALSE(channel.nextDeliveryTime().has_value());
  EXPECT_EQ(channel.send(7, 100, 1000), SendStatus::kQueued);
  EXPECT_EQ(channel.inFlight(), 1u);
  ASSERT_TRUE(channel.nextDeliveryTime().has_value());
  EXPECT_EQ(*channel.nextDeliveryTime(), 500'001'000);
  EXPECT_TRUE(channel.receive(500'000'999).empty());
  EXPECT_EQ(channel.inFlight(), 1u);
  const auto out = channel.receive(500'001'000);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].payload, 7);
  EXPECT_EQ(channel.inFlight(), 0u);
  EXPECT_FALSE(channel.nextDeliveryTime().has_value());
  EXPECT_TRUE(channel.receive(600'000'000).empty());  // delivered once only
}

TEST(DelayChannel, SimultaneousMessagesComeOutInSequenceOrder) {
  for (const bool reordering : {false, true}) {
    DelayChannel<int> channel(DelayChannelOptions{.delay_s = 0.01, .allow_reordering = reordering});
    for (int i = 0; i < 6; ++i)
      ASSERT_EQ(channel.send(10 * i, 0, 0), SendStatus::kQueued);
    const auto out = channel.receive(10 * kMs);
    ASSERT_EQ(out.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(out[i].sequence, static_cast<std::uint64_t>(i));
      EXPECT_EQ(out[i].payload, 10 * i);
    }
  }
}

TEST(DelayChannel, ReceiveTakesEverythingDueAtOnce) {
  DelayChannel<int> channel(DelayChannelOptions{.delay_s = 0.002});
  for (int i = 0; i < 10; ++i)
    channel.send(i, i * kMs, i * kMs);
  // Due at 2, 3, ..., 11 ms: at 6 ms the first five are due.
  const auto first = channel.receive(6 * kMs);
  ASSERT_EQ(first.size(), 5u);
  EXPECT_EQ(first.back().sequence, 4u);
  EXPECT_EQ(channel.inFlight(), 5u);
  EXPECT_EQ(*channel.nextDeliveryTime(), 7 * kMs);
  EXPECT_EQ(channel.receive(100 * kMs).size(), 5u);
}

TEST(DelayChannel, DeliveryTimeSaturatesInsteadOfOverflowing) {
  constexpr TimeNs kMax = std::numeric_limits<TimeNs>::max();
  DelayChannel<int> channel(DelayChannelOptions{.delay_s = 1.0});
  EXPECT_EQ(channel.send(1, 0, kMax - 10), SendStatus::kQueued);
  EXPECT_TRUE(channel.receive(kMax - 1).empty());
  const auto out = channel.receive(kMax);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].deliver_at, kMax);
}

// ---------------------------------------------------------------------------------------------
// Sender stamps

TEST(DelayChannel, StampGoingBackwardsIsRejectedWithoutUsingASequenceNumber) {
  DelayChannel<int> channel(DelayChannelOptions{.delay_s = 0.0});
  EXPECT_EQ(channel.send(1, 10, 0), SendStatus::kQueued);
  EXPECT_EQ(channel.send(2, 9, 0), SendStatus::kRejectedStampNotMonotonic);
  EXPECT_EQ(channel.send(3, 10, 0), SendStatus::kQueued);  // an equal stamp is fine
  EXPECT_EQ(channel.send(4, -5, 0), SendStatus::kRejectedStampNotMonotonic);
  EXPECT_EQ(channel.send(5, 11, 0), SendStatus::kQueued);
  const auto out = channel.receive(0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].payload, 1);
  EXPECT_EQ(out[1].payload, 3);
  EXPECT_EQ(out[2].payload, 5);
  EXPECT_EQ(out[1].sequence, 1u);
  EXPECT_EQ(out[2].sequence, 2u);
  EXPECT_EQ(out[2].sender_stamp, 11);
  const DelayChannelStats s = channel.stats();
  EXPECT_EQ(s.sent, 3u);
  EXPECT_EQ(s.rejected, 2u);
  EXPECT_EQ(s.delivered, 3u);
}

TEST(DelayChannel, ALostMessageStillCountsForStampOrder) {
  DelayChannel<int> channel(DelayChannelOptions{.loss_probability = 1.0});
  EXPECT_EQ(channel.send(1, 100, 0), SendStatus::kLost);
  EXPECT_EQ(channel.send(2, 50, 0), SendStatus::kRejectedStampNotMonotonic);
  EXPECT_EQ(channel.send(3, 100, 0), SendStatus::kLost);
  EXPECT_EQ(channel.inFlight(), 0u);
  const DelayChannelStats s = channel.stats();
  EXPECT_EQ(s.sent, 2u);
  EXPECT_EQ(s.lost, 2u);
  EXPECT_EQ(s.rejected, 1u);
}

TEST(DelayChannel, StatusNamesAreReadable) {
  EXPECT_EQ(toString(SendStatus::kQueued), "queued");
  EXPECT_EQ(toString(SendStatus::kLost), "lost");
  EXPECT_EQ(toString(SendStatus::kLostOutage), "lost: link outage");
  EXPECT_NE(toString(SendStatus::kRejectedStampNotMonotonic).find("stamp"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Property tests: jitter, loss, duplicates, reordering, over many seeds

struct SentRecord {
  SendStatus status;
  int payload;
  TimeNs stamp;
  TimeNs sent_at;
};

struct LockStepRun {
  std::vector<SentRecord> sent;          // indexed by sequence number
  std::vector<Envelope<int>> delivered;  // in receive order
  std::vector<TimeNs> received_at;       // the step at which each was received
  DelayChannelStats stats;
};

constexpr TimeNs kStep = kMs;

/// Drives a channel in lock-step at 1 kHz for `steps` steps, sending 0 to 3 messages per step
/// (scripted by `script_seed`, independent of the channel's seed), receiving at every step, then
/// drains it.
LockStepRun runLockStep(const DelayChannelOptions& options, int steps, std::uint64_t script_seed) {
  DelayChannel<int> channel(options);
  SimulatedClock clock(1'000'000'000);  // not starting at 0, to catch any use of absolute time
  std::mt19937_64 script(script_seed);
  std::uniform_int_distribution<int> count(0, 3);
  std::uniform_int_distribution<int> payload(-1'000'000, 1'000'000);
  LockStepRun run;
  TimeNs stamp = 0;
  auto receiveNow = [&] {
    for (Envelope<int>& e : channel.receive(clock)) {
      run.delivered.push_back(std::move(e));
      run.received_at.push_back(clock.now());
    }
  };
  for (int step = 0; step < steps; ++step) {
    const int n = count(script);
    for (int i = 0; i < n; ++i) {
      stamp += static_cast<TimeNs>(script() % 2) * 250'000;  // non-decreasing, repeats allowed
      const int p = payload(script);
      const SendStatus status = channel.send(p, stamp, clock);
      EXPECT_NE(status, SendStatus::kRejectedStampNotMonotonic);
      run.sent.push_back({status, p, stamp, clock.now()});
    }
    receiveNow();
    clock.advance(kStep);
  }
  for (int guard = 0; channel.inFlight() > 0 && guard < 2'000'000; ++guard) {
    EXPECT_TRUE(channel.nextDeliveryTime().has_value());
    receiveNow();
    clock.advance(kStep);
  }
  EXPECT_EQ(channel.inFlight(), 0u);
  EXPECT_FALSE(channel.nextDeliveryTime().has_value());
  run.stats = channel.stats();
  return run;
}

/// Every property the channel promises, checked on one run; returns false (with a message) on
/// the first violation.
::testing::AssertionResult checkRun(const DelayChannelOptions& o, const LockStepRun& run) {
  const TimeNs delay = referenceNs(o.delay_s);
  const TimeNs jitter = referenceNs(o.jitter_s);
  std::vector<int> originals(run.sent.size(), 0);
  std::vector<int> duplicates(run.sent.size(), 0);
  std::uint64_t lost = 0;
  for (const SentRecord& s : run.sent)
    lost += s.status == SendStatus::kLost ? 1 : 0;
  std::int64_t last_original = -1;
  std::uint64_t last_sequence_seen = 0;
  for (std::size_t i = 0; i < run.delivered.size(); ++i) {
    const Envelope<int>& e = run.delivered[i];
    if (e.sequence >= run.sent.size()) return ::testing::AssertionFailure() << "never sent";
    const SentRecord& s = run.sent[e.sequence];
    if (s.status != SendStatus::kQueued) {
      return ::testing::AssertionFailure() << "lost message " << e.sequence << " delivered";
    }
    if (e.payload != s.payload || e.sender_stamp != s.stamp || e.sent_at != s.sent_at) {
      return ::testing::AssertionFailure() << "message " << e.sequence << " altered";
    }
    const TimeNs latency = e.deliver_at - e.sent_at;
    if (latency < delay || latency > delay + jitter) {
      return ::testing::AssertionFailure()
             << "message " << e.sequence << " latency " << latency << " outside [" << delay << ", "
             << delay + jitter << "]";
    }
    // Received at the first step at or after it was due.
    if (run.received_at[i] < e.deliver_at || run.received_at[i] - kStep >= e.deliver_at) {
      return ::testing::AssertionFailure() << "message " << e.sequence << " received at "
                                           << run.received_at[i] << ", due " << e.deliver_at;
    }
    if (i > 0) {
      const Envelope<int>& prev = run.delivered[i - 1];
      if (std::tie(prev.deliver_at, prev.sequence, prev.duplicate) >=
          std::tie(e.deliver_at, e.sequence, e.duplicate)) {
        return ::testing::AssertionFailure() << "not in delivery order at " << i;
      }
    }
    if (e.duplicate) {
      if (originals[e.sequence] != 1) {
        return ::testing::AssertionFailure() << "duplicate of " << e.sequence << " came first";
      }
      ++duplicates[e.sequence];
    } else {
      ++originals[e.sequence];
      if (!o.allow_reordering && static_cast<std::int64_t>(e.sequence) <= last_original) {
        return ::testing::AssertionFailure()
               << "message " << e.sequence << " overtook " << last_original;
      }
      last_original = std::max(last_original, static_cast<std::int64_t>(e.sequence));
    }
    if (!o.allow_reordering && e.sequence < last_sequence_seen) {
      return ::testing::AssertionFailure() << "a duplicate came after a later message";
    }
    last_sequence_seen = std::max(last_sequence_seen, e.sequence);
  }
  std::uint64_t delivered_originals = 0;
  std::uint64_t delivered_duplicates = 0;
  for (std::size_t n = 0; n < run.sent.size(); ++n) {
    if (originals[n] > 1 || duplicates[n] > 1) {
      return ::testing::AssertionFailure() << "message " << n << " delivered too often";
    }
    if (run.sent[n].status == SendStatus::kQueued && originals[n] != 1) {
      return ::testing::AssertionFailure() << "queued message " << n << " never delivered";
    }
    delivered_originals += static_cast<std::uint64_t>(originals[n]);
    delivered_duplicates += static_cast<std::uint64_t>(duplicates[n]);
  }
  if (lost + delivered_originals != run.sent.size()) {
    return ::testing::AssertionFailure() << "lost + delivered originals != sent";
  }
  const DelayChannelStats& st = run.stats;
  if (st.sent != run.sent.size() || st.lost != lost || st.duplicated != delivered_duplicates ||
      st.delivered != run.delivered.size() || st.rejected != 0) {
    return ::testing::AssertionFailure() << "stats disagree with what was seen";
  }
  return ::testing::AssertionSuccess();
}

/// The schedule as (sequence, deliver_at, duplicate), in receive order.
std::vector<std::tuple<std::uint64_t, TimeNs, bool>> schedule(const LockStepRun& run) {
  std::vector<std::tuple<std::uint64_t, TimeNs, bool>> out;
  for (const Envelope<int>& e : run.delivered)
    out.emplace_back(e.sequence, e.deliver_at, e.duplicate);
  return out;
}

struct PropertyCase {
  double delay_s;
  double jitter_s;
  double loss_probability;
  double duplicate_probability;
  bool allow_reordering;
};

class Properties : public ::testing::TestWithParam<PropertyCase> {
 protected:
  DelayChannelOptions options(std::uint64_t seed) const {
    const PropertyCase c = GetParam();
    return DelayChannelOptions{.delay_s = c.delay_s,
                               .jitter_s = c.jitter_s,
                               .loss_probability = c.loss_probability,
                               .allow_reordering = c.allow_reordering,
                               .duplicate_probability = c.duplicate_probability,
                               .seed = seed};
  }
};

TEST_P(Properties, HoldForManySeeds) {
  const PropertyCase c = GetParam();
  std::uint64_t sent = 0, lost = 0, queued = 0, duplicated = 0, inversions = 0;
  double jitter_sum = 0.0;
  TimeNs jitter_min = std::numeric_limits<TimeNs>::max();
  TimeNs jitter_max = std::numeric_limits<TimeNs>::min();
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const DelayChannelOptions o = options(seed * 7919);
    const LockStepRun run = runLockStep(o, 1500, seed);
    ASSERT_TRUE(checkRun(o, run)) << "seed " << o.seed;
    sent += run.sent.size();
    lost += run.stats.lost;
    queued += run.sent.size() - run.stats.lost;
    duplicated += run.stats.duplicated;
    std::uint64_t max_seq = 0;
    for (std::size_t i = 0; i < run.delivered.size(); ++i) {
      const Envelope<int>& e = run.delivered[i];
      if (e.duplicate) continue;
      if (i > 0 && e.sequence < max_seq) ++inversions;
      max_seq = std::max(max_seq, e.sequence);
      const TimeNs j = e.deliver_at - e.sent_at - referenceNs(c.delay_s);
      jitter_sum += static_cast<double>(j);
      jitter_min = std::min(jitter_min, j);
      jitter_max = std::max(jitter_max, j);
    }
  }
  ASSERT_GT(sent, 50'000u);
  // Loss and duplication happen at the configured rates (within 5 standard deviations).
  const auto withinRate = [](std::uint64_t hits, std::uint64_t trials, double p) {
    const double n = static_cast<double>(trials);
    return std::abs(static_cast<double>(hits) - p * n) <= 5.0 * std::sqrt(n * p * (1 - p)) + 1e-9;
  };
  EXPECT_TRUE(withinRate(lost, sent, c.loss_probability)) << lost << " of " << sent;
  EXPECT_TRUE(withinRate(duplicated, queued, c.duplicate_probability))
      << duplicated << " of " << queued;
  const TimeNs jitter = referenceNs(c.jitter_s);
  if (c.allow_reordering) {
    // The raw jitter is uniform on [0, jitter]: its mean is jitter / 2 and it reaches both ends.
    const double mean = jitter_sum / static_cast<double>(queued);
    EXPECT_NEAR(mean, 0.5 * static_cast<double>(jitter), 0.01 * static_cast<double>(jitter) + 1);
    EXPECT_LE(jitter_min, jitter / 100);
    EXPECT_GE(jitter_max, jitter - jitter / 100);
    // Jitter much larger than the send interval must reorder something.
    if (jitter > 10 * kStep) {
      EXPECT_GT(inversions, 0u);
    }
  } else {
    EXPECT_EQ(inversions, 0u);
  }
}

TEST_P(Properties, SameSeedSameScheduleOtherSeedOtherSchedule) {
  const PropertyCase c = GetParam();
  const LockStepRun a = runLockStep(options(42), 800, 5);
  const LockStepRun b = runLockStep(options(42), 800, 5);
  const LockStepRun other = runLockStep(options(43), 800, 5);
  ASSERT_EQ(a.sent.size(), b.sent.size());
  for (std::size_t n = 0; n < a.sent.size(); ++n)
    ASSERT_EQ(a.sent[n].status, b.sent[n].status);
  EXPECT_EQ(schedule(a), schedule(b));
  if (c.jitter_s > 0.0 || c.loss_probability > 0.0 || c.duplicate_probability > 0.0) {
    EXPECT_NE(schedule(a), schedule(other));
  }
}

INSTANTIATE_TEST_SUITE_P(
    DelayChannel, Properties,
    ::testing::Values(PropertyCase{0.5, 0.2, 0.3, 0.1, false},    // everything, in order
                      PropertyCase{0.5, 0.2, 0.3, 0.1, true},     // everything, reordering
                      PropertyCase{0.5, 0.0, 0.0, 0.0, false},    // the paper's plain delay
                      PropertyCase{0.0, 0.05, 0.1, 0.3, true},    // jitter without delay
                      PropertyCase{0.25, 0.2, 0.0, 0.5, false},   // many duplicates, in order
                      PropertyCase{0.005, 0.2, 0.3, 0.0, true},   // jitter >> delay
                      PropertyCase{0.5, 0.001, 0.05, 0.2, false}  // jitter ~ one step
                      ));

TEST(DelayChannelProperties, HoldForRandomOptions) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> delay(0.0, 0.6);
  std::uniform_real_distribution<double> jitter(0.0, 0.2);
  std::uniform_real_distribution<double> loss(0.0, 0.3);
  std::uniform_real_distribution<double> duplicate(0.0, 0.3);
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    const DelayChannelOptions o{.delay_s = delay(rng),
                                .jitter_s = seed % 5 == 0 ? 0.0 : jitter(rng),
                                .loss_probability = loss(rng),
                                .allow_reordering = seed % 2 == 0,
                                .duplicate_probability = duplicate(rng),
                                .seed = rng()};
    const LockStepRun run = runLockStep(o, 400, seed);
    ASSERT_TRUE(checkRun(o, run)) << "seed " << o.seed << " delay " << o.delay_s << " jitter "
                                  << o.jitter_s << " reordering " << o.allow_reordering;
  }
}

// The jitter is uniform on the closed range [0, jitter] in whole nanoseconds: with a 3 ns jitter
// each of 0, 1, 2, 3 ns comes up a quarter of the time, and nothing else ever does.
TEST(DelayChannelProperties, JitterIsUniformOnTheClosedRange) {
  DelayChannel<int> channel(
      DelayChannelOptions{.delay_s = 0.0, .jitter_s = 3e-9, .allow_reordering = true, .seed = 5});
  ASSERT_EQ(channel.jitterNs(), 3);
  constexpr int kMessages = 40'000;
  for (int i = 0; i < kMessages; ++i)
    ASSERT_EQ(channel.send(i, 0, 1000), SendStatus::kQueued);
  std::vector<int> histogram(5, 0);
  for (const Envelope<int>& e : channel.receive(std::numeric_limits<TimeNs>::max())) {
    const TimeNs j = e.deliver_at - 1000;
    ASSERT_GE(j, 0);
    ASSERT_LE(j, 3);
    ++histogram[static_cast<std::size_t>(j)];
  }
  const double expected = kMessages / 4.0;
  const double sigma = std::sqrt(kMessages * 0.25 * 0.75);
  for (int j = 0; j <= 3; ++j)
    EXPECT_NEAR(histogram[j], expected, 5 * sigma) << j << " ns";
}

// With reordering off, every delivery (a duplicate included) is max(its own time, the previous
// delivery's). The fate of a message depends on (seed, sequence) only, so the same seed with
// reordering on shows each message's own time: the in-order schedule must be its running max.
TEST(DelayChannelProperties, InOrderScheduleIsTheRunningMaxOfTheFreeOne) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    DelayChannelOptions o{.delay_s = 0.3,
                          .jitter_s = 0.2,
                          .loss_probability = 0.2,
                          .duplicate_probability = 0.25,
                          .seed = seed};
    o.allow_reordering = true;
    const LockStepRun free_run = runLockStep(o, 600, seed);
    o.allow_reordering = false;
    const LockStepRun ordered_run = runLockStep(o, 600, seed);
    ASSERT_TRUE(checkRun(o, ordered_run));

    auto expected = schedule(free_run);
    std::sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) {
      return std::tie(std::get<0>(a), std::get<2>(a)) < std::tie(std::get<0>(b), std::get<2>(b));
    });
    TimeNs running = std::numeric_limits<TimeNs>::min();
    for (auto& [sequence, deliver_at, duplicate] : expected) {
      running = std::max(running, deliver_at);
      deliver_at = running;
    }
    ASSERT_EQ(schedule(ordered_run), expected) << "seed " << seed;
  }
}

// Changing the loss probability does not reshuffle the other messages' jitter (common random
// numbers: a lossy and a lossless run of the same seed can be compared message by message).
TEST(DelayChannelProperties, LossDoesNotChangeTheSurvivorsJitter) {
  DelayChannelOptions o{.delay_s = 0.5, .jitter_s = 0.2, .allow_reordering = true, .seed = 9};
  const LockStepRun lossless = runLockStep(o, 1000, 3);
  o.loss_probability = 0.3;
  const LockStepRun lossy = runLockStep(o, 1000, 3);
  std::vector<TimeNs> deliver_at(lossless.sent.size(), -1);
  for (const Envelope<int>& e : lossless.delivered)
    deliver_at[e.sequence] = e.deliver_at;
  ASSERT_GT(lossy.stats.lost, 0u);
  for (const Envelope<int>& e : lossy.delivered) {
    ASSERT_EQ(e.deliver_at, deliver_at[e.sequence]) << "message " << e.sequence;
  }
}

// ---------------------------------------------------------------------------------------------
// Windows: outages, jitter, loss and reordering for the messages sent in a stretch of time

struct WindowRun {
  std::vector<SendStatus> status;        // indexed by sequence number (nothing is rejected)
  std::vector<TimeNs> sent_at;           // indexed by sequence number
  std::vector<Envelope<int>> delivered;  // in delivery order
  DelayChannelStats stats;
};

/// Sends message i at channel time i * step for i < messages, then drains the channel.
WindowRun sendEveryStep(const DelayChannelOptions& options, TimeNs step, int messages) {
  DelayChannel<int> channel(options);
  WindowRun run;
  for (int i = 0; i < messages; ++i) {
    const TimeNs now = static_cast<TimeNs>(i) * step;
    run.status.push_back(channel.send(i, now, now));
    run.sent_at.push_back(now);
  }
  run.delivered = channel.receive(std::numeric_limits<TimeNs>::max());
  EXPECT_EQ(channel.inFlight(), 0u);
  run.stats = channel.stats();
  return run;
}

bool sentIn(TimeNs sent_at, double start_s, double end_s) {
  return sent_at >= referenceNs(start_s) && sent_at < referenceNs(end_s);
}

/// The counters agree with the statuses and the envelopes, and the drained channel balances.
::testing::AssertionResult checkCounts(const WindowRun& run) {
  std::uint64_t lost = 0, outage = 0, duplicates = 0;
  for (const SendStatus s : run.status) {
    lost += s == SendStatus::kLost ? 1 : 0;
    outage += s == SendStatus::kLostOutage ? 1 : 0;
  }
  for (const Envelope<int>& e : run.delivered) {
    if (run.status[e.sequence] != SendStatus::kQueued) {
      return ::testing::AssertionFailure() << "lost message " << e.sequence << " delivered";
    }
    duplicates += e.duplicate ? 1 : 0;
  }
  const DelayChannelStats& st = run.stats;
  if (st.sent != run.status.size() || st.lost != lost + outage || st.outage_lost != outage ||
      st.duplicated != duplicates || st.delivered != run.delivered.size()) {
    return ::testing::AssertionFailure() << "stats disagree with what was seen";
  }
  if (st.sent != st.lost + st.delivered - st.duplicated) {
    return ::testing::AssertionFailure() << "sent != lost + delivered - duplicated";
  }
  return ::testing::AssertionSuccess();
}

TEST(DelayChannelWindows, AnOutageLosesExactlyTheMessagesSentInIt) {
  DelayChannelOptions o{.delay_s = 0.01};
  o.windows = {LinkWindow{.start_s = 0.2, .end_s = 0.3, .outage = true}};
  const WindowRun run = sendEveryStep(o, kMs, 1000);
  for (std::size_t n = 0; n < run.status.size(); ++n) {
    const bool down = n >= 200 && n < 300;
    EXPECT_EQ(run.status[n], down ? SendStatus::kLostOutage : SendStatus::kQueued) << n;
  }
  ASSERT_EQ(run.delivered.size(), 900u);
  for (std::size_t i = 0; i < run.delivered.size(); ++i) {
    const Envelope<int>& e = run.delivered[i];
    // The sequence numbers skip the outage: the receiver sees the gap.
    EXPECT_EQ(e.sequence, i < 200 ? i : i + 100);
    EXPECT_EQ(e.deliver_at, e.sent_at + referenceNs(0.01));  // the base delay, no jitter
  }
  EXPECT_TRUE(checkCounts(run));
  EXPECT_EQ(run.stats.lost, 100u);
  EXPECT_EQ(run.stats.outage_lost, 100u);

  // The window is [start, end) to the nanosecond.
  DelayChannel<int> channel(o);
  EXPECT_EQ(channel.send(1, 0, 199'999'999), SendStatus::kQueued);
  EXPECT_EQ(channel.send(2, 0, 200'000'000), SendStatus::kLostOutage);
  EXPECT_EQ(channel.send(3, 0, 299'999'999), SendStatus::kLostOutage);
  EXPECT_EQ(channel.send(4, 0, 300'000'000), SendStatus::kQueued);
  const auto out = channel.receive(std::numeric_limits<TimeNs>::max());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].sequence, 0u);
  EXPECT_EQ(out[1].sequence, 3u);
}

TEST(DelayChannelWindows, AnOutageOnTopOfLossAndDuplicatesKeepsTheBalance) {
  DelayChannelOptions o{.delay_s = 0.01, .loss_probability = 0.2, .duplicate_probability = 0.3};
  o.windows = {LinkWindow{.start_s = 0.2, .end_s = 0.3, .outage = true, .loss_probability = 0.0}};
  const WindowRun run = sendEveryStep(o, kMs, 1000);
  std::uint64_t lost_outside = 0;
  for (std::size_t n = 0; n < run.status.size(); ++n) {
    if (n >= 200 && n < 300) {
      EXPECT_EQ(run.status[n], SendStatus::kLostOutage) << n;
    } else {
      EXPECT_NE(run.status[n], SendStatus::kLostOutage) << n;
      lost_outside += run.status[n] == SendStatus::kLost ? 1 : 0;
    }
  }
  EXPECT_GT(lost_outside, 0u);
  EXPECT_GT(run.stats.duplicated, 0u);
  EXPECT_TRUE(checkCounts(run));
  EXPECT_EQ(run.stats.outage_lost, 100u);
  EXPECT_EQ(run.stats.lost, 100u + lost_outside);
}

// Base reordering on, so that outside the window nothing waits: there the delay is exact.
TEST(DelayChannelWindows, AJitterWindowBoundsTheDelayByItsOwnJitter) {
  DelayChannelOptions o{.delay_s = 0.1, .allow_reordering = true, .duplicate_probability = 0.3};
  o.windows = {LinkWindow{.start_s = 1.0, .end_s = 2.0, .jitter_s = 0.05}};
  const WindowRun run = sendEveryStep(o, kMs, 3000);
  ASSERT_TRUE(checkCounts(run));
  const TimeNs delay = referenceNs(0.1);
  const TimeNs jitter = referenceNs(0.05);
  TimeNs longest = 0;
  std::uint64_t duplicates_inside = 0;
  std::int64_t last_inside = -1;
  for (const Envelope<int>& e : run.delivered) {
    const TimeNs latency = e.deliver_at - e.sent_at;
    if (!sentIn(e.sent_at, 1.0, 2.0)) {
      ASSERT_EQ(latency, delay) << "message " << e.sequence;
      continue;
    }
    ASSERT_GE(latency, delay) << "message " << e.sequence;
    ASSERT_LE(latency, delay + jitter) << "message " << e.sequence;
    longest = std::max(longest, latency);
    duplicates_inside += e.duplicate ? 1 : 0;
    if (!e.duplicate) {
      // The window does not allow reordering: its messages come out in send order.
      ASSERT_GT(static_cast<std::int64_t>(e.sequence), last_inside);
      last_inside = static_cast<std::int64_t>(e.sequence);
    }
  }
  EXPECT_GE(longest, delay + jitter * 9 / 10);  // the window's jitter is used, not the base's 0
  EXPECT_GT(duplicates_inside, 0u);
}

// With the base in order, a message sent just after a window of larger jitter waits behind the
// window's last deliveries, and no longer than that.
TEST(DelayChannelWindows, AfterAJitterWindowInOrderMessagesWaitOnlyBehindIt) {
  DelayChannelOptions o{.delay_s = 0.1};
  o.windows = {LinkWindow{.start_s = 1.0, .end_s = 2.0, .jitter_s = 0.05}};
  const WindowRun run = sendEveryStep(o, kMs, 3000);
  ASSERT_TRUE(checkCounts(run));
  ASSERT_EQ(run.delivered.size(), 3000u);
  const TimeNs delay = referenceNs(0.1);
  const TimeNs jitter = referenceNs(0.05);
  bool waited = false;
  for (std::size_t i = 0; i < run.delivered.size(); ++i) {
    const Envelope<int>& e = run.delivered[i];
    ASSERT_EQ(e.sequence, i);  // in order throughout
    const TimeNs latency = e.deliver_at - e.sent_at;
    ASSERT_GE(latency, delay);
    if (e.sent_at < referenceNs(1.0) || e.sent_at >= referenceNs(2.05)) {
      ASSERT_EQ(latency, delay) << "message " << e.sequence;
    } else if (sentIn(e.sent_at, 1.0, 2.0)) {
      ASSERT_LE(latency, delay + jitter) << "message " << e.sequence;
    } else {
      // Behind the window's messages, all sent before 2 s.
      ASSERT_LE(e.deliver_at, referenceNs(2.0) + delay + jitter) << "message " << e.sequence;
      waited = waited || latency > delay;
    }
  }
  EXPECT_TRUE(waited);
}

TEST(DelayChannelWindows, ALossWindowLosesAtItsRateAndOnlyInside) {
  // Reordering on, so that each survivor's delivery is its own jitter word, comparable below.
  DelayChannelOptions o{.delay_s = 0.1, .jitter_s = 0.02, .allow_reordering = true, .seed = 17};
  o.windows = {LinkWindow{.start_s = 1.0,
                          .end_s = 11.0,
                          .jitter_s = 0.02,
                          .loss_probability = 0.1,
                          .allow_reordering = true}};
  const WindowRun run = sendEveryStep(o, kMs, 12'000);
  ASSERT_TRUE(checkCounts(run));
  EXPECT_EQ(run.stats.outage_lost, 0u);
  std::uint64_t inside = 0, lost_inside = 0;
  for (std::size_t n = 0; n < run.status.size(); ++n) {
    if (sentIn(run.sent_at[n], 1.0, 11.0)) {
      ++inside;
      lost_inside += run.status[n] == SendStatus::kLost ? 1 : 0;
    } else {
      EXPECT_EQ(run.status[n], SendStatus::kQueued) << n;
    }
  }
  ASSERT_EQ(inside, 10'000u);
  EXPECT_GE(lost_inside, 800u);
  EXPECT_LE(lost_inside, 1200u);
  EXPECT_EQ(run.stats.lost, lost_inside);

  // The window compares the same loss and jitter words with its own values: inside it, the same
  // messages are lost as with a 10 % base loss, and every survivor keeps its delivery time.
  DelayChannelOptions reference = o;
  reference.windows.clear();
  reference.loss_probability = 0.1;
  const WindowRun plain = sendEveryStep(reference, kMs, 12'000);
  std::vector<TimeNs> deliver_at(plain.status.size(), -1);
  for (const Envelope<int>& e : plain.delivered)
    deliver_at[e.sequence] = e.deliver_at;
  for (std::size_t n = 0; n < run.status.size(); ++n) {
    if (sentIn(run.sent_at[n], 1.0, 11.0)) {
      ASSERT_EQ(run.status[n], plain.status[n]) << n;
    }
  }
  for (const Envelope<int>& e : run.delivered) {
    if (deliver_at[e.sequence] >= 0) {
      ASSERT_EQ(e.deliver_at, deliver_at[e.sequence]) << e.sequence;
    }
  }
}

TEST(DelayChannelWindows, ReorderingHappensInsideAWindowAndNeverAcrossItsEnd) {
  DelayChannelOptions o{.delay_s = 0.1, .jitter_s = 0.01, .duplicate_probability = 0.2, .seed = 5};
  o.windows = {LinkWindow{.start_s = 1.0, .end_s = 2.0, .jitter_s = 0.2, .allow_reordering = true}};
  const WindowRun run = sendEveryStep(o, kMs, 3000);
  ASSERT_TRUE(checkCounts(run));
  const TimeNs delay = referenceNs(0.1);
  // Every envelope, by sequence then original before duplicate: the latest delivery of anything
  // sent before each message, for the in-order rule.
  std::vector<Envelope<int>> by_send(run.delivered);
  std::sort(by_send.begin(), by_send.end(), [](const Envelope<int>& a, const Envelope<int>& b) {
    return std::tie(a.sequence, a.duplicate) < std::tie(b.sequence, b.duplicate);
  });
  std::uint64_t inversions_inside = 0;
  TimeNs latest_before = std::numeric_limits<TimeNs>::min();  // over envelopes sent earlier
  TimeNs latest_of_window = std::numeric_limits<TimeNs>::min();
  for (std::size_t i = 0; i < by_send.size(); ++i) {
    const Envelope<int>& e = by_send[i];
    const TimeNs latency = e.deliver_at - e.sent_at;
    ASSERT_GE(latency, delay);
    if (sentIn(e.sent_at, 1.0, 2.0)) {
      ASSERT_LE(latency, delay + referenceNs(0.2)) << "message " << e.sequence;
      if (!e.duplicate && e.deliver_at < latest_before) ++inversions_inside;
      latest_of_window = std::max(latest_of_window, e.deliver_at);
    } else {
      // In order, before and after the window: never before anything sent earlier, so nothing
      // sent after the window's end overtakes one of its messages.
      ASSERT_GE(e.deliver_at, latest_before) << "message " << e.sequence;
      if (e.sent_at >= referenceNs(2.0)) {
        ASSERT_GE(e.deliver_at, latest_of_window);
      }
    }
    latest_before = std::max(latest_before, e.deliver_at);
  }
  EXPECT_GT(inversions_inside, 100u);
}

TEST(DelayChannelWindows, SameSeedSameScheduleOtherSeedOtherSchedule) {
  // runLockStep's clock starts at 1 s and steps 1 ms, 1500 steps: the windows fall inside.
  const auto options = [](std::uint64_t seed) {
    DelayChannelOptions o{.delay_s = 0.05,
                          .jitter_s = 0.01,
                          .loss_probability = 0.05,
                          .duplicate_probability = 0.1,
                          .seed = seed};
    o.windows = {LinkWindow{.start_s = 1.1, .end_s = 1.2, .outage = true},
                 LinkWindow{.start_s = 1.3,
                            .end_s = 1.6,
                            .jitter_s = 0.15,
                            .loss_probability = 0.2,
                            .allow_reordering = true},
                 LinkWindow{.start_s = 1.8, .end_s = 2.0, .loss_probability = 0.5}};
    return o;
  };
  const LockStepRun a = runLockStep(options(42), 1500, 5);
  const LockStepRun b = runLockStep(options(42), 1500, 5);
  const LockStepRun other = runLockStep(options(43), 1500, 5);
  ASSERT_EQ(a.sent.size(), b.sent.size());
  std::uint64_t outage = 0;
  for (std::size_t n = 0; n < a.sent.size(); ++n) {
    ASSERT_EQ(a.sent[n].status, b.sent[n].status);
    outage += a.sent[n].status == SendStatus::kLostOutage ? 1 : 0;
  }
  EXPECT_GT(outage, 0u);
  EXPECT_EQ(a.stats.outage_lost, outage);
  EXPECT_EQ(a.stats.sent, a.stats.lost + a.stats.delivered - a.stats.duplicated);
  EXPECT_EQ(schedule(a), schedule(b));
  EXPECT_NE(schedule(a), schedule(other));
}

/// FNV-1a over every send status and every envelope's (sequence, deliver_at, duplicate) of a run
/// with jitter, loss and duplicates: 5000 steps of 1 ms from 1 s, 0-2 sends per step.
std::uint64_t scheduleHash(const DelayChannelOptions& o) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto add = [&h](std::uint64_t word) {
    for (int i = 0; i < 8; ++i) {
      h ^= (word >> (8 * i)) & 0xffU;
      h *= 1099511628211ULL;
    }
  };
  const auto addAll = [&add](const std::vector<Envelope<int>>& envelopes) {
    for (const Envelope<int>& e : envelopes) {
      add(e.sequence);
      add(static_cast<std::uint64_t>(e.deliver_at));
      add(e.duplicate ? 1 : 0);
    }
  };
  DelayChannel<int> channel(o);
  for (int step = 0; step < 5000; ++step) {
    const TimeNs now = 1'000'000'000 + static_cast<TimeNs>(step) * kMs;
    for (int k = 0; k < step % 3; ++k)
      add(static_cast<std::uint64_t>(channel.send(k, now, now)));
    addAll(channel.receive(now));
  }
  addAll(channel.receive(std::numeric_limits<TimeNs>::max()));
  return h;
}

// Bit for bit what the channel did before windows existed: the hashes were computed with that
// code. A window that repeats the base conditions, or one the run never reaches, changes nothing.
TEST(DelayChannelWindows, WithoutEffectiveWindowsTheScheduleIsAsBefore) {
  for (const bool reordering : {false, true}) {
    DelayChannelOptions o{.delay_s = 0.3,
                          .jitter_s = 0.2,
                          .loss_probability = 0.2,
                          .allow_reordering = reordering,
                          .duplicate_probability = 0.25,
                          .seed = 77};
    const std::uint64_t before = reordering ? 0x637b5d44c5d78bccULL : 0x8e8e7178fee75d83ULL;
    EXPECT_EQ(scheduleHash(o), before) << "reordering " << reordering;
    o.windows = {LinkWindow{.start_s = 0.0,
                            .end_s = 1000.0,
                            .jitter_s = 0.2,
                            .loss_probability = 0.2,
                            .allow_reordering = reordering}};
    EXPECT_EQ(scheduleHash(o), before) << "reordering " << reordering;
    o.windows = {LinkWindow{.start_s = 100.0, .end_s = 200.0, .outage = true}};
    EXPECT_EQ(scheduleHash(o), before) << "reordering " << reordering;
  }
}

// ---------------------------------------------------------------------------------------------
// Threads: one sender, one receiver, at the same time

TEST(DelayChannelThreads, WallClockHundredThousandMessagesNoneLostInOrder) {
  constexpr int kMessages = 100'000;
  const WallClock clock;
  DelayChannel<int> channel(DelayChannelOptions{.delay_s = 0.001, .jitter_s = 0.0005, .seed = 3});
  const TimeNs delay = referenceNs(0.001);
  const TimeNs jitter = referenceNs(0.0005);
  std::atomic<bool> sender_ok{true};
  const auto start = std::chrono::steady_clock::now();
  std::thread sender([&] {
    for (int i = 0; i < kMessages; ++i) {
      const TimeNs now = clock.now();
      if (channel.send(i, now, now) != SendStatus::kQueued) sender_ok = false;
    }
  });
  int received = 0;
  bool in_order = true;
  bool intact = true;
  bool on_time = true;
  const auto deadline = start + std::chrono::seconds(10);  // a hang fails instead of blocking
  while (received < kMessages && std::chrono::steady_clock::now() < deadline) {
    const TimeNs now = clock.now();
    for (const Envelope<int>& e : channel.receive(now)) {
      in_order = in_order && e.sequence == static_cast<std::uint64_t>(received);
      intact = intact && e.payload == received && e.sender_stamp == e.sent_at && !e.duplicate;
      const TimeNs latency = e.deliver_at - e.sent_at;
      on_time = on_time && e.deliver_at <= now && latency >= delay && latency <= delay + jitter;
      ++received;
    }
  }
  sender.join();
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(sender_ok.load());
  EXPECT_EQ(received, kMessages);
  EXPECT_TRUE(in_order);
  EXPECT_TRUE(intact);
  EXPECT_TRUE(on_time);
  const DelayChannelStats s = channel.stats();
  EXPECT_EQ(s.sent, static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(s.delivered, static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(channel.inFlight(), 0u);
  RecordProperty("elapsed_s", std::to_string(elapsed_s));
  std::printf("100000 messages through a WallClock channel in %.3f s\n", elapsed_s);
}

TEST(DelayChannelThreads, SharedSimulatedClockWithLossAndDuplicates) {
  constexpr int kMessages = 100'000;
  constexpr TimeNs kTick = 1000;  // the sender advances the shared clock 1 us per message
  SimulatedClock clock(0);
  DelayChannel<int> channel(DelayChannelOptions{.delay_s = 0.0005,
                                                .jitter_s = 0.0002,
                                                .loss_probability = 0.1,
                                                .duplicate_probability = 0.1,
                                                .seed = 11});
  std::vector<SendStatus> statuses(kMessages);
  std::atomic<bool> sender_done{false};
  std::thread sender([&] {
    for (int i = 0; i < kMessages; ++i) {
      statuses[static_cast<std::size_t>(i)] = channel.send(i, clock.now(), clock);
      clock.advance(kTick);
    }
    clock.advance(referenceNs(0.0007));  // let everything in flight fall due
    sender_done = true;
  });
  std::vector<Envelope<int>> delivered;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    const bool done = sender_done.load();  // read before the last receive, so it sees everything
    for (Envelope<int>& e : channel.receive(clock))
      delivered.push_back(std::move(e));
    if (done || std::chrono::steady_clock::now() > deadline) break;
  }
  sender.join();
  ASSERT_EQ(channel.inFlight(), 0u);
  std::uint64_t lost = 0;
  for (const SendStatus s : statuses)
    lost += s == SendStatus::kLost ? 1 : 0;
  std::uint64_t originals = 0;
  std::int64_t last = -1;
  bool in_order = true;
  for (const Envelope<int>& e : delivered) {
    if (e.duplicate) continue;
    ++originals;
    in_order = in_order && static_cast<std::int64_t>(e.sequence) > last &&
               statuses[e.sequence] == SendStatus::kQueued &&
               e.payload == static_cast<int>(e.sequence);
    last = static_cast<std::int64_t>(e.sequence);
  }
  EXPECT_TRUE(in_order);
  EXPECT_GT(lost, 0u);
  EXPECT_EQ(lost + originals, static_cast<std::uint64_t>(kMessages));
  const DelayChannelStats s = channel.stats();
  EXPECT_EQ(s.delivered, delivered.size());
  EXPECT_EQ(s.delivered - s.duplicated, originals);
}

}  // namespace
}  // namespace sarpd::teleop
