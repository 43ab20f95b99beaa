#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::teleop {
namespace {

TEST(TimeConversion, SecondsToNsHandValues) {
  EXPECT_EQ(secondsToNs(0.0), 0);
  EXPECT_EQ(secondsToNs(0.5), 500'000'000);
  EXPECT_EQ(secondsToNs(1.0), 1'000'000'000);
  EXPECT_EQ(secondsToNs(0.001), 1'000'000);  // 0.001 is not exact in binary: rounding matters
  EXPECT_EQ(secondsToNs(0.1), 100'000'000);
  EXPECT_EQ(secondsToNs(1.0 / 60.0), 16'666'667);
  EXPECT_EQ(secondsToNs(-0.25), -250'000'000);
  EXPECT_EQ(secondsToNs(3600.0 * 24.0), 86'400'000'000'000);
}

TEST(TimeConversion, SecondsToNsRoundsToNearest) {
  EXPECT_EQ(secondsToNs(0.4e-9), 0);
  EXPECT_EQ(secondsToNs(0.6e-9), 1);
  EXPECT_EQ(secondsToNs(-0.6e-9), -1);
  EXPECT_EQ(secondsToNs(1.4e-9), 1);
  EXPECT_EQ(secondsToNs(2.5e-6 + 0.7e-9), 2501);
  // Truncation would give 999'999 for 0.001 - 0.3 ns; rounding gives 1'000'000.
  EXPECT_EQ(secondsToNs(0.001 - 0.3e-9), 1'000'000);
}

TEST(TimeConversion, SecondsToNsRejectsWhatDoesNotFit) {
  EXPECT_THROW(static_cast<void>(secondsToNs(std::numeric_limits<double>::quiet_NaN())), Error);
  EXPECT_THROW(static_cast<void>(secondsToNs(std::numeric_limits<double>::infinity())), Error);
  EXPECT_THROW(static_cast<void>(secondsToNs(-std::numeric_limits<double>::infinity())), Error);
  EXPECT_THROW(static_cast<void>(secondsToNs(1e10)), Error);  // 317 years
  EXPECT_THROW(static_cast<void>(secondsToNs(-1e10)), Error);
  EXPECT_EQ(secondsToNs(9e9), 9'000'000'000'000'000'000);  // 285 years still fits
}

TEST(TimeConversion, NsToSecondsHandValues) {
  EXPECT_EQ(nsToSeconds(0), 0.0);
  EXPECT_EQ(nsToSeconds(500'000'000), 0.5);
  EXPECT_EQ(nsToSeconds(-1'500'000'000), -1.5);
  EXPECT_EQ(nsToSeconds(1'000'000), 0.001);  // the double nearest to 1e-3
  EXPECT_EQ(nsToSeconds(1), 1e-9);
}

TEST(TimeConversion, RoundTripIsExactForIntegerNanoseconds) {
  std::mt19937_64 rng(3);
  // Up to 1e14 ns (28 h) the double keeps far more than one-nanosecond resolution.
  std::uniform_int_distribution<TimeNs> ns(-100'000'000'000'000, 100'000'000'000'000);
  for (int i = 0; i < 100000; ++i) {
    const TimeNs t = ns(rng);
    ASSERT_EQ(secondsToNs(nsToSeconds(t)), t);
  }
}

TEST(SimulatedClock, StartsWhereToldAndAdvancesExactly) {
  SimulatedClock clock(-7);
  EXPECT_EQ(clock.now(), -7);
  EXPECT_EQ(clock.advance(7), 0);
  // 10 000 steps of 1 ms are exactly 10 s: integers do not drift.
  for (int i = 0; i < 10000; ++i)
    clock.advance(1'000'000);
  EXPECT_EQ(clock.now(), 10'000'000'000);
  EXPECT_EQ(clock.advance(0), 10'000'000'000);
}

TEST(SimulatedClock, SetMovesForwardAndAcceptsTheSameTime) {
  SimulatedClock clock(100);
  clock.set(100);
  EXPECT_EQ(clock.now(), 100);
  clock.set(250);
  EXPECT_EQ(clock.now(), 250);
}

TEST(SimulatedClock, RefusesToGoBackwards) {
  SimulatedClock clock(1000);
  try {
    clock.set(999);
    FAIL() << "set() went backwards";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SimulatedClock::set"), std::string::npos) << e.what();
  }
  EXPECT_EQ(clock.now(), 1000);
  EXPECT_THROW(clock.advance(-1), Error);
  EXPECT_EQ(clock.now(), 1000);
}

TEST(SimulatedClock, RefusesToOverflow) {
  SimulatedClock clock(std::numeric_limits<TimeNs>::max() - 5);
  EXPECT_THROW(clock.advance(6), Error);
  EXPECT_EQ(clock.now(), std::numeric_limits<TimeNs>::max() - 5);
  EXPECT_EQ(clock.advance(5), std::numeric_limits<TimeNs>::max());
}

TEST(SimulatedClock, IsAClock) {
  SimulatedClock simulated(42);
  const Clock& clock = simulated;
  EXPECT_EQ(clock.now(), 42);
  simulated.advance(8);
  EXPECT_EQ(clock.now(), 50);
}

TEST(SimulatedClock, ConcurrentReadersSeeMonotonicTimeAndWritersNeverLoseSteps) {
  SimulatedClock clock(0);
  constexpr int kSteps = 200000;
  std::atomic<bool> done{false};
  std::atomic<int> backwards{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 2; ++r) {
    readers.emplace_back([&] {
      TimeNs last = clock.now();
      while (!done.load()) {
        const TimeNs t = clock.now();
        if (t < last) backwards.fetch_add(1);
        last = t;
      }
    });
  }
  // Two advancers (steps of 1 and 3) and a setter that re-sets the time it just read: with the
  // compare-and-swap no step is lost and set() never moves time back (a plain store would).
  std::thread ones([&] {
    for (int i = 0; i < kSteps; ++i)
      clock.advance(1);
  });
  std::thread threes([&] {
    for (int i = 0; i < kSteps; ++i)
      clock.advance(3);
  });
  std::thread setter([&] {
    for (int i = 0; i < kSteps; ++i) {
      try {
        clock.set(clock.now());
      } catch (const Error&) {
        // An advance() came in between: that set() would have gone backwards, and was refused.
      }
    }
  });
  ones.join();
  threes.join();
  setter.join();
  done.store(true);
  for (std::thread& t : readers)
    t.join();
  EXPECT_EQ(backwards.load(), 0);
  EXPECT_EQ(clock.now(), TimeNs{4} * kSteps);
}

TEST(WallClock, CountsFromItsConstruction) {
  const auto before = std::chrono::steady_clock::now();
  const WallClock clock;
  const auto after = std::chrono::steady_clock::now();
  EXPECT_GE(clock.origin(), before);
  EXPECT_LE(clock.origin(), after);
  const TimeNs t = clock.now();
  EXPECT_GE(t, 0);
  EXPECT_LT(t, 1'000'000'000);  // well under a second after construction
}

TEST(WallClock, FollowsSteadyClock) {
  const WallClock clock;
  const TimeNs t0 = clock.now();
  const auto s0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto s1 = std::chrono::steady_clock::now();
  const TimeNs t1 = clock.now();
  const TimeNs steady_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(s1 - s0).count();
  EXPECT_GE(steady_ns, 20'000'000);
  EXPECT_GE(t1 - t0, steady_ns);  // the clock reads bracket the steady_clock reads
  EXPECT_LT(t1 - t0, steady_ns + 50'000'000);
}

TEST(WallClock, SharedOriginGivesComparableTimes) {
  const auto origin = std::chrono::steady_clock::now() - std::chrono::seconds(3);
  const WallClock a(origin);
  const WallClock b(origin);
  const TimeNs ta = a.now();
  const TimeNs tb = b.now();
  EXPECT_GE(ta, 3'000'000'000);
  EXPECT_GE(tb, ta);
  EXPECT_LT(tb - ta, 100'000'000);
}

TEST(WallClock, NeverGoesBackwards) {
  const WallClock clock;
  TimeNs last = clock.now();
  for (int i = 0; i < 100000; ++i) {
    const TimeNs t = clock.now();
    ASSERT_GE(t, last);
    last = t;
  }
}

}  // namespace
}  // namespace sarpd::teleop
