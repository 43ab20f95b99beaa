#include <gtest/gtest.h>

#include <sarpd/viewer/delay_line.hpp>

namespace sarpd::viewer {
namespace {

TEST(DelayLine, ReleasesEachMessageOnceItsDelayHasPassedInSendOrder) {
  DelayLine<int> line;
  line.push(1, 0);
  line.push(2, 10);
  line.push(3, 20);
  EXPECT_TRUE(line.pop(99, 100).empty());
  EXPECT_EQ(line.pop(100, 100), std::vector<int>{1});
  EXPECT_EQ(line.pop(125, 100), std::vector<int>({2, 3}));
  EXPECT_EQ(line.size(), 0u);
}

TEST(DelayLine, ADelayChangedInFlightAppliesToWhatIsStillInTheLine) {
  DelayLine<int> line;
  for (int i = 0; i < 5; ++i)
    line.push(i, 10 * i);
  // A shorter delay: everything sent 30 or more before now comes out at once, in order.
  EXPECT_EQ(line.pop(50, 20), std::vector<int>({0, 1, 2, 3}));
  // A longer one: a pause, nothing overtakes.
  EXPECT_TRUE(line.pop(60, 100).empty());
  EXPECT_EQ(line.pop(140, 100), std::vector<int>{4});
}

}  // namespace
}  // namespace sarpd::viewer
