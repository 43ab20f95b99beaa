// When the console displays (display_pacer.hpp).

#include <gtest/gtest.h>

#include <sarpd/sim/display_pacer.hpp>

namespace sarpd::sim {
namespace {

constexpr TimeNs kPeriod = 100'000;

TEST(DisplayPacer, TheFirstNewFrameIsShownAtOnceNothingElseBeforeIt) {
  const DisplayPacer pacer(kPeriod);
  EXPECT_FALSE(pacer.due(true).has_value());
  EXPECT_TRUE(pacer.displayNow(5, true));
  EXPECT_FALSE(pacer.displayNow(1'000'000, false));
}

TEST(DisplayPacer, ANewFrameWaitsAPeriodAfterTheLastDisplayLessAMicrosecond) {
  DisplayPacer pacer(kPeriod);
  pacer.displayed(1'000'000, true);
  EXPECT_EQ(pacer.due(true), 1'000'000 + kPeriod - 1000);
  EXPECT_FALSE(pacer.displayNow(1'000'000 + kPeriod / 2, true));  // a bunch: wait
  EXPECT_TRUE(pacer.displayNow(1'000'000 + kPeriod - 1, true));   // rounding: no wait
}

TEST(DisplayPacer, WithoutNewFramesTheLastIsRepeatedAfterOneAndAHalfPeriodsThenEachPeriod) {
  DisplayPacer pacer(kPeriod);
  pacer.displayed(1'000'000, true);
  EXPECT_EQ(pacer.due(false), 1'000'000 + kPeriod + kPeriod / 2);
  EXPECT_FALSE(pacer.displayNow(1'000'000 + kPeriod + 1, false));  // a frame 1 ns late: no fault
  EXPECT_TRUE(pacer.displayNow(1'000'000 + kPeriod + kPeriod / 2, false));
  pacer.displayed(1'150'000, false);
  EXPECT_EQ(pacer.due(false), 1'250'000);
  pacer.displayed(1'250'000, false);
  EXPECT_EQ(pacer.due(false), 1'350'000);
  // A frame after the gap is shown when it comes: the repeats do not hold it back.
  EXPECT_EQ(pacer.due(true), 1'099'000);
  pacer.displayed(1'300'000, true);
  EXPECT_EQ(pacer.due(false), 1'450'000);
  EXPECT_EQ(pacer.due(true), 1'399'000);
}

TEST(DisplayPacer, APeriodOfZeroIsAnError) {
  EXPECT_THROW(DisplayPacer(0), Error);
}

}  // namespace
}  // namespace sarpd::sim
