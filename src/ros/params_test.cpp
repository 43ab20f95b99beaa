#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/problem_log.hpp>

namespace sarpd::ros1 {
namespace {

TEST(Params, JoinTopicPutsOneSlashBetween) {
  EXPECT_EQ(joinTopic("", "PSM1/measured_js"), "PSM1/measured_js");
  EXPECT_EQ(joinTopic("/sarpd/delayed", "PSM1/measured_js"), "/sarpd/delayed/PSM1/measured_js");
  EXPECT_EQ(joinTopic("/sarpd/delayed/", "/PSM1/measured_js"), "/sarpd/delayed/PSM1/measured_js");
  EXPECT_EQ(joinTopic("/", "PSM1/servo_cp"), "/PSM1/servo_cp");
}

TEST(Params, MastersFollowDvrksPairing) {
  EXPECT_EQ(defaultMasters({"PSM2", "PSM1"}), (std::vector<std::string>{"MTML", "MTMR"}));
  EXPECT_THROW((void)defaultMasters({"PSM3"}), Error);
}

TEST(ProblemLog, FirstIsTrueOncePerKeyAndEveryOneIsCounted) {
  ProblemLog log;
  EXPECT_TRUE(log.first("/a: wrong size"));
  EXPECT_FALSE(log.first("/a: wrong size"));
  EXPECT_TRUE(log.first("/b: NaN"));
  EXPECT_EQ(log.count("/a: wrong size"), 2U);
  EXPECT_EQ(log.total(), 3U);
}

}  // namespace
}  // namespace sarpd::ros1
