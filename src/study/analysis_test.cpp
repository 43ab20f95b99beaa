#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/study/analysis.hpp>
#include <sarpd/study/trials_csv.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::study {
namespace {

namespace fs = std::filesystem;
using sarpd::testing::errorOf;

const fs::path kSample =
    (sarpd::shippedDataDir().parent_path() / "tests" / "data" / "study") / "sample_trials.csv";

// The sample's recorded trials per condition, participants in file order (P01..P08, "Doe, Jane",
// P10), read off tests/data/study/sample_trials.csv by Python's csv module: weighted errors by
// Table I and completion times.
struct Expected {
  const char* condition;
  std::vector<double> weighted_errors;
  std::vector<double> times_s;
  // Python's statistics.mean / statistics.stdev of the two (exact rational arithmetic).
  double we_mean, we_sd, time_mean, time_sd;
};
const std::vector<Expected> kExpected{
    {"no-sarpd-d0",
     {0, 3, 0, 5, 1, 1, 4, 0, 0, 4},
     {38.7, 26.7, 37.0, 53.5, 25.8, 23.0, 42.9, 19.9, 39.0, 32.2},
     1.8,
     1.9888578520235063,
     33.87,
     10.322365146720117},
    {"no-sarpd-d1",
     {5, 2, 0, 2, 12, 1, 1, 0, 2, 0},
     {69.0, 79.7, 54.1, 66.2, 30.4, 60.8, 64.8, 45.7, 59.1, 44.0},
     2.5,
     3.6590830666833583,
     57.38,
     14.278328566981035},
    {"sarpd-d1",
     {4, 7, 3, 7, 0, 2, 7, 0, 3, 6},
     {41.3, 54.9, 47.7, 52.0, 43.6, 55.5, 48.8, 49.9, 55.7, 52.7},
     3.9,
     2.766867462592951,
     50.21,
     4.9552329242259985},
};

// Mean and sample sd written out here, apart from statistics.cpp.
double handMean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return s / static_cast<double>(v.size());
}
double handSd(const std::vector<double>& v) {
  const double m = handMean(v);
  double s = 0;
  for (double x : v)
    s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

AnalysisOptions optionsFor(const std::string& file) {
  AnalysisOptions o;
  o.file_name = file;
  return o;
}

std::string analysisError(const std::string& text) {
  return errorOf(
      [&] { (void)analyzeTrials(parseTrialsCsv(text, "trials.csv"), optionsFor("trials.csv")); });
}

const std::string kHeader = trialsCsvHeader() + "\n";
std::string row(const std::string& participant, const std::string& condition, int practice = 0,
                const std::string& time = "30", int touch_peg = 0) {
  return participant + "," + condition + ",1," + std::to_string(practice) + "," + time + "," +
         std::to_string(touch_peg) + ",0,0,0,0,0,0,0,\n";
}

TEST(Analysis, SampleFileGivesTableIII) {
  const StudyAnalysis a = analyzeTrials(readTrialsCsv(kSample), optionsFor(kSample.string()));
  ASSERT_EQ(a.participants.size(), 10u);
  EXPECT_EQ(a.participants[8], "Doe, Jane");
  EXPECT_EQ(a.trials.size(), 30u);  // practice rows left out
  ASSERT_EQ(a.conditions.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Expected& e = kExpected[i];
    const ConditionSummary& c = a.conditions[i];
    SCOPED_TRACE(e.condition);
    EXPECT_EQ(c.condition, e.condition);
    EXPECT_EQ(c.n, 10u);
    EXPECT_EQ(c.weighted_errors, e.weighted_errors);
    EXPECT_EQ(c.completion_times_s, e.times_s);
    EXPECT_NEAR(c.weighted_error.mean, e.we_mean, 1e-12);
    EXPECT_NEAR(c.weighted_error.sd, e.we_sd, 1e-12);
    EXPECT_NEAR(c.completion_s.mean, e.time_mean, 1e-12);
    EXPECT_NEAR(c.completion_s.sd, e.time_sd, 1e-12);
    EXPECT_NEAR(c.weighted_error.sd, handSd(e.weighted_errors), 1e-12);
    EXPECT_NEAR(c.completion_s.mean, handMean(e.times_s), 1e-12);
  }
  EXPECT_EQ(a.conditions[0].label, "No SARPD, d = 0 s");
  EXPECT_EQ(a.conditions[2].label, "SARPD, d = 1 s");

  ASSERT_EQ(a.pairs.size(), 3u);
  EXPECT_EQ(a.pairs[0].condition_a, "no-sarpd-d0");
  EXPECT_EQ(a.pairs[0].condition_b, "no-sarpd-d1");
  EXPECT_EQ(a.pairs[2].condition_a, "no-sarpd-d1");
  EXPECT_EQ(a.pairs[2].condition_b, "sarpd-d1");
  // The times of no-sarpd-d1 against sarpd-d1 are the reference script's
  // sample_times_d1_vs_sarpd_n10 (tests/study/t_test_reference.py, mpmath).
  const PairedTTest& t = a.pairs[2].completion_s;
  EXPECT_EQ(t.n, 10u);
  EXPECT_NEAR(t.mean_difference, 7.17, 1e-9);
  EXPECT_NEAR(t.t, 1.6624736515842775609, 1e-9);
  EXPECT_NEAR(t.p_two_sided, 0.13078124521054194482, 1e-9);
  EXPECT_NEAR(a.pairs[2].completion_relative_change, (50.21 - 57.38) / 57.38, 1e-12);
  // Every trial's weighted error and time.
  EXPECT_EQ(a.trials[0].participant, "P01");
  EXPECT_EQ(a.trials[0].condition, "no-sarpd-d0");
  EXPECT_EQ(a.trials[0].weighted_error, 0);
  EXPECT_DOUBLE_EQ(a.trials[0].completion_s, 38.7);
}

TEST(Analysis, SampleFileOutputs) {
  const StudyAnalysis a = analyzeTrials(readTrialsCsv(kSample), optionsFor(kSample.string()));
  const fs::path dir = sarpd::testing::testDirectory() / "new" / "out";  // created
  writeStudyOutputs(a, dir);

  const std::string md = sarpd::testing::readText(dir / "summary.md");
  EXPECT_NE(md.find("| No SARPD, d = 0 s | 10 | 1.8 ± 2.0 | 33.9 ± 10.3 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| No SARPD, d = 1 s | 10 | 2.5 ± 3.7 | 57.4 ± 14.3 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| SARPD, d = 1 s | 10 | 3.9 ± 2.8 | 50.2 ± 5.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| No SARPD, d = 1 s | SARPD, d = 1 s | completion time | 7.17 | 1.66e+00 | "
                    "9 | 1.31e-01 | no | -12.5 % |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| No SARPD, d = 0 s | SARPD, d = 1 s | weighted error |"), std::string::npos);
  EXPECT_NE(md.find("two-sided paired t-test"), std::string::npos);
  EXPECT_NE(md.find("| Doe, Jane | sarpd-d1 | 3 |"), std::string::npos) << md;

  const nlohmann::json j = nlohmann::json::parse(sarpd::testing::readText(dir / "stats.json"));
  ASSERT_EQ(j.at("conditions").size(), 3u);
  EXPECT_EQ(j["conditions"][1]["condition"], "no-sarpd-d1");
  EXPECT_EQ(j["conditions"][1]["n"], 10);
  EXPECT_DOUBLE_EQ(j["conditions"][1]["weighted_error"]["mean"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(j["conditions"][1]["completion_s"]["sd"].get<double>(),
                   a.conditions[1].completion_s.sd);  // full precision
  ASSERT_EQ(j.at("pairs").size(), 3u);
  const nlohmann::json& pair = j["pairs"][2];
  EXPECT_EQ(pair["condition_a"], "no-sarpd-d1");
  EXPECT_DOUBLE_EQ(pair["completion_s"]["p"].get<double>(), a.pairs[2].completion_s.p_two_sided);
  for (const char* key : {"t", "df", "p", "mean_difference", "sd_difference", "n"}) {
    EXPECT_TRUE(pair["weighted_error"].contains(key)) << key;
    EXPECT_TRUE(pair["completion_s"].contains(key)) << key;
  }
  EXPECT_TRUE(pair.contains("completion_relative_change"));
  ASSERT_EQ(j.at("trials").size(), 30u);
  EXPECT_EQ(j["trials"][0]["participant"], "P01");
  EXPECT_TRUE(j["trials"][0].contains("weighted_error"));
  EXPECT_TRUE(j["trials"][0].contains("line"));

  for (const char* png : {"weighted_error.png", "completion_time.png"}) {
    const cv::Mat image = cv::imread((dir / png).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << png;
    EXPECT_GT(image.cols, 100);
    cv::Scalar mean, sd;
    cv::meanStdDev(image, mean, sd);
    EXPECT_GT(sd[0] + sd[1] + sd[2], 1.0) << png << " is one colour";
  }
}

TEST(Analysis, UnknownCondition) {
  const std::string text = kHeader + row("P1", "no-sarpd-d0") + row("P1", "sarpd-d2");
  EXPECT_EQ(analysisError(text),
            "trials.csv:3: unknown condition \"sarpd-d2\" (known: no-sarpd-d0, no-sarpd-d1, "
            "sarpd-d1)");
}

TEST(Analysis, UnpairedParticipant) {
  const std::string text = kHeader + row("P1", "no-sarpd-d0") + row("P1", "sarpd-d1") +
                           "# P2 missed a session\n" + row("P2", "no-sarpd-d0", 1) +
                           row("P2", "no-sarpd-d0");
  EXPECT_EQ(analysisError(text),
            "trials.csv:5: unpaired participant P2: no recorded trial in condition sarpd-d1");
}

TEST(Analysis, DuplicateRecordedTrial) {
  const std::string text = kHeader + row("P1", "no-sarpd-d0") + row("P1", "no-sarpd-d0", 1) +
                           row("P2", "no-sarpd-d0") + row("P1", "no-sarpd-d0");
  const std::string message = analysisError(text);
  EXPECT_EQ(message.rfind("trials.csv:5: participant P1 has two recorded trials in condition "
                          "no-sarpd-d0 (lines 2 and 5)",
                          0),
            0u)
      << message;
}

TEST(Analysis, CustomConditionsAndTooFewParticipants) {
  AnalysisOptions o = optionsFor("x.csv");
  o.conditions = {"b", "a"};
  const std::string text = kHeader + row("P1", "a", 0, "10", 1) + row("P1", "b", 0, "20") +
                           row("P2", "a", 0, "12", 3) + row("P2", "b", 0, "21");
  const StudyAnalysis a = analyzeTrials(parseTrialsCsv(text, "x.csv"), o);
  ASSERT_EQ(a.conditions.size(), 2u);
  EXPECT_EQ(a.conditions[0].condition, "b");
  EXPECT_EQ(a.conditions[0].label, "b");
  EXPECT_DOUBLE_EQ(a.conditions[1].weighted_error.mean, 2.0);
  ASSERT_EQ(a.pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(a.pairs[0].completion_s.mean_difference, 9.5);  // b - a

  const std::string one = kHeader + row("P1", "a") + row("P1", "b");
  EXPECT_NE(errorOf([&] {
              (void)analyzeTrials(parseTrialsCsv(one, "x.csv"), o);
            }).find("x.csv: recorded trials of 1 participant"),
            std::string::npos);
  o.conditions = {"a", "a"};
  EXPECT_NE(errorOf([&] { o.validate(); }).find("AnalysisOptions.conditions: \"a\" appears twice"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::study
