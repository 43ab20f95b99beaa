#include <gtest/gtest.h>

#include <sarpd/study/error_kind.hpp>
#include <sarpd/study/trial.hpp>

namespace sarpd::study {
namespace {

TEST(ErrorKind, WeightsAreTableI) {
  // Paper Table I, top to bottom.
  const int expected[kErrorKindCount] = {1, 2, 2, 3, 4, 4, 10, 20};
  for (ErrorKind kind : kAllErrorKinds)
    EXPECT_EQ(weight(kind), expected[index(kind)]) << name(kind);
}

TEST(ErrorKind, NamesRoundTrip) {
  for (ErrorKind kind : kAllErrorKinds) {
    ASSERT_TRUE(errorKindNamed(name(kind)).has_value()) << name(kind);
    EXPECT_EQ(*errorKindNamed(name(kind)), kind);
  }
  EXPECT_FALSE(errorKindNamed("touch_nothing").has_value());
}

TEST(ErrorKind, WeightedErrorOfMixedCounts) {
  // 2 touch peg, 1 touch ground, 1 drop ring, 3 extra stretch seconds, 1 knocked-down peg:
  // 2*1 + 1*2 + 1*3 + 3*4 + 1*20 = 39.
  ErrorCounts counts{};
  counts[index(ErrorKind::kTouchPeg)] = 2;
  counts[index(ErrorKind::kTouchGround)] = 1;
  counts[index(ErrorKind::kDropRing)] = 1;
  counts[index(ErrorKind::kStretchExtraSecond)] = 3;
  counts[index(ErrorKind::kKnockDownPeg)] = 1;
  EXPECT_EQ(weightedError(counts), 39);
  Trial trial;
  trial.errors = counts;
  EXPECT_EQ(weightedError(trial), 39);
  EXPECT_EQ(weightedError(ErrorCounts{1, 1, 1, 1, 1, 1, 1, 1}), 46);
  EXPECT_EQ(weightedError(ErrorCounts{}), 0);
}

}  // namespace
}  // namespace sarpd::study
