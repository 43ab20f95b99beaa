#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/study/trials_csv.hpp>
#include <sarpd/testing/files.hpp>
#include <sarpd/viewer/trial_recorder.hpp>

namespace sarpd::viewer {
namespace {

using study::ErrorKind;

TEST(TrialRecorder, CountsErrorsOnlyWhileATrialRunsAndAppendsItToTheCsv) {
  const auto csv = sarpd::testing::testDirectory() / "trials.csv";
  TrialRecorder r(csv);
  r.count(ErrorKind::kTouchPeg, 0);  // no trial yet: not counted
  r.start(teleop::secondsToNs(2.0), "P01", "sarpd-d1", false);
  EXPECT_TRUE(r.recording());
  r.count(ErrorKind::kTouchPeg, 0);
  r.count(ErrorKind::kTouchPeg, 0);
  r.count(ErrorKind::kDropRing, 0);
  r.adjust(ErrorKind::kKnockDownPeg, 1);
  r.adjust(ErrorKind::kDropRing, -5);  // never below 0
  EXPECT_NEAR(r.elapsedS(teleop::secondsToNs(3.5)), 1.5, 1e-12);
  const std::optional<study::Trial> t = r.stop(teleop::secondsToNs(49.25));
  ASSERT_TRUE(t);
  EXPECT_FALSE(r.recording());
  EXPECT_DOUBLE_EQ(t->completion_s, 47.25);
  EXPECT_EQ(t->errors[study::index(ErrorKind::kTouchPeg)], 2);
  EXPECT_EQ(t->errors[study::index(ErrorKind::kDropRing)], 0);
  EXPECT_EQ(t->errors[study::index(ErrorKind::kKnockDownPeg)], 1);
  EXPECT_EQ(study::weightedError(*t), 2 * 1 + 20);
  EXPECT_EQ(t->trial, 1);
  EXPECT_FALSE(r.stop(0));  // nothing runs

  const std::vector<study::Trial> back = study::readTrialsCsv(csv);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].participant, "P01");
  EXPECT_EQ(back[0].condition, "sarpd-d1");
  EXPECT_DOUBLE_EQ(back[0].completion_s, 47.25);
  EXPECT_EQ(back[0].errors, t->errors);
}

TEST(TrialRecorder, NumbersTrialsOnFromWhatTheCsvHolds) {
  const auto csv = sarpd::testing::testDirectory() / "trials.csv";
  {
    TrialRecorder r(csv);
    r.start(0, "P01", "no-sarpd-d1", true);
    (void)r.stop(teleop::secondsToNs(30.0));
    r.start(0, "P01", "no-sarpd-d1", false);
    EXPECT_EQ(r.stop(teleop::secondsToNs(31.0))->trial, 2);
  }
  TrialRecorder again(csv);  // a new session on the same file
  again.start(0, "P01", "no-sarpd-d1", false);
  EXPECT_EQ(again.stop(1)->trial, 3);
  again.start(0, "P02", "no-sarpd-d1", false);
  EXPECT_EQ(again.stop(1)->trial, 1);
  EXPECT_EQ(study::readTrialsCsv(csv).size(), 4u);
}

TEST(TrialRecorder, AbortedTrialsAreNotWrittenAndBadStartsAreErrors) {
  const auto csv = sarpd::testing::testDirectory() / "trials.csv";
  TrialRecorder r(csv);
  EXPECT_THROW(r.start(0, "", "sarpd-d1", false), Error);
  EXPECT_THROW(r.start(0, "P01", "", false), Error);
  r.start(0, "P01", "sarpd-d1", false);
  EXPECT_THROW(r.start(0, "P01", "sarpd-d1", false), Error);
  r.count(ErrorKind::kTouchGround, 0);
  r.abort();
  EXPECT_FALSE(r.recording());
  EXPECT_EQ(r.counts()[study::index(ErrorKind::kTouchGround)], 0);
  EXPECT_FALSE(std::filesystem::exists(csv));
}

TEST(TrialRecorder, AnUnreadableCsvIsAnErrorAtOnce) {
  const auto csv = sarpd::testing::writeText(sarpd::testing::testDirectory() / "trials.csv",
                                             "participant,condition\nP01,x\n");
  EXPECT_THROW(TrialRecorder{csv}, Error);
}

}  // namespace
}  // namespace sarpd::viewer
