#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/study/trials_csv.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::study {
namespace {

namespace fs = std::filesystem;
using sarpd::testing::errorOf;
using sarpd::testing::replaced;

const std::string kHeader =
    "participant,condition,trial,practice,completion_s,touch_peg,touch_ground,stretch_handoff,"
    "drop_ring,stretch_on_peg,stretch_extra_s,move_peg,knock_down_peg,started_utc";

// Line 1 header, 2 a comment, 3 blank, 4-6 trials.
const std::string kGood = kHeader +
                          "\n"
                          "# a comment\n"
                          "\n"
                          "P1,no-sarpd-d0,1,1,31.5,1,0,0,0,0,0,0,0,2026-12-20T10:00:00Z\n"
                          "P1,no-sarpd-d0,2,0,29.25,0,1,0,1,0,0,0,0,\n"
                          "\"Doe, \"\"JD\"\" Jane\",sarpd-d1,1,0,48,0,0,0,0,0,2,1,0,x\n";

// The error of parsing `text` as "trials.csv".
std::string parseError(const std::string& text) {
  return errorOf([&] { (void)parseTrialsCsv(text, "trials.csv"); });
}

TEST(TrialsCsv, HeaderIsTheDocumentedOne) {
  EXPECT_EQ(trialsCsvHeader(), kHeader);
}

TEST(TrialsCsv, ParsesRowsWithLinesQuotesAndComments) {
  const std::vector<Trial> trials = parseTrialsCsv(kGood, "trials.csv");
  ASSERT_EQ(trials.size(), 3u);
  EXPECT_EQ(trials[0].participant, "P1");
  EXPECT_EQ(trials[0].condition, "no-sarpd-d0");
  EXPECT_TRUE(trials[0].practice);
  EXPECT_EQ(trials[0].line, 4);
  EXPECT_EQ(trials[0].started_utc, "2026-12-20T10:00:00Z");
  EXPECT_EQ(trials[1].trial, 2);
  EXPECT_FALSE(trials[1].practice);
  EXPECT_DOUBLE_EQ(trials[1].completion_s, 29.25);
  EXPECT_EQ(weightedError(trials[1]), 2 + 3);
  EXPECT_EQ(trials[1].started_utc, "");
  EXPECT_EQ(trials[2].participant, "Doe, \"JD\" Jane");
  EXPECT_EQ(trials[2].line, 6);
  EXPECT_EQ(weightedError(trials[2]), 2 * 4 + 10);
}

TEST(TrialsCsv, AnyColumnOrderAndNoStartedColumn) {
  const std::string text =
      "knock_down_peg,move_peg,stretch_extra_s,stretch_on_peg,drop_ring,stretch_handoff,"
      "touch_ground,touch_peg,completion_s,practice,trial,condition,participant\r\n"
      "1,0,0,0,0,0,0,3,12.5,0,1,c,P\r\n";
  const std::vector<Trial> trials = parseTrialsCsv(text, "t.csv");
  ASSERT_EQ(trials.size(), 1u);
  EXPECT_EQ(trials[0].participant, "P");
  EXPECT_EQ(weightedError(trials[0]), 23);
  EXPECT_DOUBLE_EQ(trials[0].completion_s, 12.5);
}

// Each bad file: one error, naming the file and the line.
TEST(TrialsCsv, MissingColumnNamesItOnTheHeaderLine) {
  const std::string message = parseError(replaced(kGood, "move_peg,", ""));
  EXPECT_EQ(message.rfind("trials.csv:1: ", 0), 0u) << message;
  EXPECT_NE(message.find("missing column \"move_peg\""), std::string::npos) << message;
  // After leading comments the header is not on line 1.
  const std::string later = parseError("# study\n\n" + replaced(kGood, "participant,", ""));
  EXPECT_EQ(later.rfind("trials.csv:3: ", 0), 0u) << later;
  EXPECT_NE(later.find("\"participant\""), std::string::npos) << later;
}

TEST(TrialsCsv, DuplicatedAndUnknownColumns) {
  const std::string twice = parseError(replaced(kGood, "started_utc", "trial"));
  EXPECT_EQ(twice.rfind("trials.csv:1: ", 0), 0u) << twice;
  EXPECT_NE(twice.find("column \"trial\" appears twice"), std::string::npos) << twice;
  const std::string unknown = parseError(replaced(kGood, "started_utc", "notes"));
  EXPECT_EQ(unknown.rfind("trials.csv:1: ", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("unknown column \"notes\""), std::string::npos) << unknown;
}

TEST(TrialsCsv, NonNumericTime) {
  const std::string message = parseError(replaced(kGood, "29.25", "\"12,5\""));
  EXPECT_EQ(message, "trials.csv:5: completion_s: \"12,5\" is not a number");
  const std::string word = parseError(replaced(kGood, "29.25", "fast"));
  EXPECT_EQ(word, "trials.csv:5: completion_s: \"fast\" is not a number");
}

TEST(TrialsCsv, NegativeOrNonFiniteTime) {
  EXPECT_EQ(parseError(replaced(kGood, "29.25", "-3")),
            "trials.csv:5: completion_s: \"-3\" is not a finite time >= 0");
  EXPECT_EQ(parseError(replaced(kGood, "29.25", "inf")),
            "trials.csv:5: completion_s: \"inf\" is not a finite time >= 0");
  EXPECT_EQ(parseError(replaced(kGood, "29.25", "nan")),
            "trials.csv:5: completion_s: \"nan\" is not a finite time >= 0");
}

TEST(TrialsCsv, BadCounts) {
  const std::string row6 = "48,0,0,0,0,0,2,1,0,x";
  EXPECT_EQ(parseError(replaced(kGood, row6, "48,0,0,0,0,0,2.5,1,0,x")),
            "trials.csv:6: stretch_extra_s: \"2.5\" is not an integer");
  const std::string negative = parseError(replaced(kGood, row6, "48,0,0,0,0,0,2,-1,0,x"));
  EXPECT_EQ(negative.rfind("trials.csv:6: move_peg: -1 is negative", 0), 0u) << negative;
  EXPECT_EQ(parseError(replaced(kGood, row6, "48,0,0,0,0,0,2,1,,x")),
            "trials.csv:6: knock_down_peg: \"\" is not an integer");
  const std::string trial = parseError(replaced(kGood, "P1,no-sarpd-d0,2,", "P1,no-sarpd-d0,0,"));
  EXPECT_EQ(trial.rfind("trials.csv:5: trial: 0", 0), 0u) << trial;
}

TEST(TrialsCsv, PracticeMustBeZeroOrOne) {
  EXPECT_EQ(parseError(replaced(kGood, "P1,no-sarpd-d0,2,0,", "P1,no-sarpd-d0,2,yes,")),
            "trials.csv:5: practice: \"yes\" is not 0 or 1");
}

TEST(TrialsCsv, EmptyParticipantAndWrongFieldCount) {
  EXPECT_EQ(parseError(replaced(kGood, "P1,no-sarpd-d0,2,", ",no-sarpd-d0,2,")),
            "trials.csv:5: participant: empty");
  const std::string count = parseError(replaced(kGood, "29.25,", "29.25,0,"));
  EXPECT_EQ(count, "trials.csv:5: 15 fields, expected 14 as in the header");
  // A name with a comma but no quotes splits into one field too many.
  const std::string comma = parseError(replaced(kGood, "\"Doe, \"\"JD\"\" Jane\"", "Doe, Jane"));
  EXPECT_EQ(comma.rfind("trials.csv:6: 15 fields", 0), 0u) << comma;
  const std::string quote = parseError(replaced(kGood, "\"Doe, \"\"JD\"\" Jane\"", "\"Doe"));
  EXPECT_EQ(quote.rfind("trials.csv:6: ", 0), 0u) << quote;
  EXPECT_NE(quote.find("unterminated quote"), std::string::npos) << quote;
}

TEST(TrialsCsv, NoHeader) {
  EXPECT_NE(parseError("# nothing\n\n").find("trials.csv: no header row"), std::string::npos);
}

TEST(TrialsCsv, ReadNamesThePath) {
  const fs::path dir = sarpd::testing::testDirectory();
  const fs::path file = sarpd::testing::writeText(dir / "bad.csv", replaced(kGood, "29.25", "x"));
  const std::string message = errorOf([&] { (void)readTrialsCsv(file); });
  EXPECT_EQ(message.rfind(file.string() + ":5: completion_s: ", 0), 0u) << message;
  const std::string missing = errorOf([&] { (void)readTrialsCsv(dir / "missing.csv"); });
  EXPECT_NE(missing.find("missing.csv: cannot open file"), std::string::npos) << missing;
}

TEST(TrialsCsv, AppendTwiceThenParseRoundTrips) {
  const fs::path dir = sarpd::testing::testDirectory();
  const fs::path file = dir / "trials.csv";
  Trial a;
  a.participant = "Doe, \"JD\" Jane";
  a.condition = "sarpd-d1";
  a.trial = 3;
  a.practice = false;
  a.completion_s = 49.123456789012345;
  a.errors = {1, 0, 2, 0, 0, 3, 0, 1};
  a.started_utc = "2026-12-20T10:00:00Z";
  Trial b;
  b.participant = " padded ";
  b.condition = "no-sarpd-d0";
  b.practice = true;
  b.completion_s = 0.1 + 0.2;  // not a short decimal
  Trial c = b;
  c.participant = "#3";  // not a comment
  appendTrialCsv(file, a);
  appendTrialCsv(file, b);
  appendTrialCsv(file, c);
  const std::string text = sarpd::testing::readText(file);
  EXPECT_EQ(text.rfind(kHeader + "\n", 0), 0u) << text;
  const std::vector<Trial> back = readTrialsCsv(file);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Trial& want = i == 0 ? a : i == 1 ? b : c;
    EXPECT_EQ(back[i].participant, want.participant);
    EXPECT_EQ(back[i].condition, want.condition);
    EXPECT_EQ(back[i].trial, want.trial);
    EXPECT_EQ(back[i].practice, want.practice);
    EXPECT_EQ(back[i].completion_s, want.completion_s);  // exactly: full precision
    EXPECT_EQ(back[i].errors, want.errors);
    EXPECT_EQ(back[i].started_utc, want.started_utc);
    EXPECT_EQ(back[i].line, static_cast<int>(i) + 2);
  }
}

TEST(TrialsCsv, AppendWritesTheHeaderToAnEmptyFileAndRefusesAnother) {
  const fs::path dir = sarpd::testing::testDirectory();
  Trial t;
  t.participant = "P";
  t.condition = "c";
  const fs::path empty = sarpd::testing::writeText(dir / "empty.csv", "");
  appendTrialCsv(empty, t);
  EXPECT_EQ(readTrialsCsv(empty).size(), 1u);

  const std::string other = "participant,condition\nP,c\n";
  const fs::path foreign = sarpd::testing::writeText(dir / "other.csv", other);
  const std::string message = errorOf([&] { appendTrialCsv(foreign, t); });
  EXPECT_NE(message.find("other.csv: cannot append: the header"), std::string::npos) << message;
  EXPECT_EQ(sarpd::testing::readText(foreign), other);  // untouched

  Trial bad = t;
  bad.participant = "";
  EXPECT_NE(errorOf([&] { appendTrialCsv(empty, bad); }).find("Trial.participant: empty"),
            std::string::npos);
  bad = t;
  bad.errors[2] = -1;
  EXPECT_NE(errorOf([&] { appendTrialCsv(empty, bad); }).find("negative"), std::string::npos);
  EXPECT_EQ(readTrialsCsv(empty).size(), 1u);
}

}  // namespace
}  // namespace sarpd::study
