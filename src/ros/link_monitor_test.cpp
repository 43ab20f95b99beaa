#include <gtest/gtest.h>

#include <sarpd/ros/link_monitor.hpp>

namespace sarpd::ros1 {
namespace {

constexpr TimeNs kMs = 1'000'000;

TEST(LinkMonitor, SaysOnceWhenLostAndOnceWhenBackWithTheGap) {
  LinkMonitor link(500 * kMs);
  EXPECT_FALSE(link.check(10'000 * kMs));  // never up: nothing to lose
  const auto first = link.arrived(1000 * kMs);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->state, LinkMonitor::State::kUp);
  EXPECT_EQ(first->gap, 0);
  EXPECT_FALSE(link.arrived(1033 * kMs));
  EXPECT_FALSE(link.check(1500 * kMs));  // 467 ms: not yet
  const auto lost = link.check(1533 * kMs);
  ASSERT_TRUE(lost);
  EXPECT_EQ(lost->state, LinkMonitor::State::kLost);
  EXPECT_EQ(lost->gap, 500 * kMs);
  EXPECT_FALSE(link.check(2000 * kMs));  // said once
  EXPECT_EQ(link.state(), LinkMonitor::State::kLost);
  const auto back = link.arrived(4033 * kMs);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->state, LinkMonitor::State::kUp);
  EXPECT_EQ(back->gap, 3000 * kMs);
  EXPECT_FALSE(link.arrived(4066 * kMs));
}

}  // namespace
}  // namespace sarpd::ros1
