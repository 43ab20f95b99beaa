#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/report.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<FrameMetrics> frames(bool with_tracking) {
  std::vector<FrameMetrics> out;
  for (int i = 0; i < 90; ++i) {
    FrameMetrics f;
    f.frame = i;
    f.t = 1'000'000'000 + static_cast<TimeNs>(i) * 33'333'333;
    f.tools.resize(2);
    for (int k = 0; k < 2; ++k) {
      ToolFrameMetrics& m = f.tools[static_cast<std::size_t>(k)];
      if (i >= 30) m.prediction_iou = 0.9 + 0.05 * std::sin(0.1 * i + k);  // none in the delay
      m.prediction_tip_error = 0.002 + 0.001 * std::cos(0.05 * i);
      m.kinematics_only_tip_error = 0.009;
      if (with_tracking) m.tracking_tip_error = 0.003;
    }
    f.display_fps = 30.0;
    f.render_fps = 58.0 + (i % 5);
    f.passthrough_fps = 120.0;
    out.push_back(f);
  }
  return out;
}

RunInfo runInfo() {
  RunInfo r;
  r.scenario = "peg-transfer";
  r.seed = 7;
  r.delay_s = 1.0;
  r.tool_names = {"PSM1", "PSM2"};
  return r;
}

MetricsSummary summaryOf(const std::vector<FrameMetrics>& fs_) {
  MetricsAccumulator acc;
  for (const auto& f : fs_)
    acc.add(f);
  return acc.summary();
}

// A plot is a valid PNG of the requested size with drawn content: many non-white pixels, but far
// from all, and more than two colours (axes, labels, curves).
void expectPlot(const fs::path& file, const ReportOptions& options) {
  const cv::Mat img = cv::imread(file.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << file;
  EXPECT_EQ(img.cols, options.plot_width);
  EXPECT_EQ(img.rows, options.plot_height);
  cv::Mat gray;
  cv::extractChannel(img, gray, 0);
  const double non_white =
      static_cast<double>(cv::countNonZero(gray < 250)) / static_cast<double>(img.total());
  EXPECT_GT(non_white, 0.005) << file;
  EXPECT_LT(non_white, 0.5) << file;
  // Coloured curves: some pixel where the channels differ strongly (not grey).
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  cv::Mat hi = cv::max(cv::max(ch[0], ch[1]), ch[2]);
  cv::Mat lo = cv::min(cv::min(ch[0], ch[1]), ch[2]);
  EXPECT_GT(cv::countNonZero(hi - lo > 60), 50) << file;
}

TEST(Report, WritesMarkdownAndPlots) {
  const fs::path tmp = sarpd::testing::testDirectory();
  const fs::path dir = tmp / "out" / "nested";  // created by writeReport
  const auto f = frames(true);
  const ReportOptions options;
  const ReportFiles files = writeReport(dir, summaryOf(f), f, runInfo(), options);
  EXPECT_EQ(files.report, dir / "report.md");
  for (const fs::path& p : {files.iou_plot, files.tip_error_plot, files.fps_plot}) {
    SCOPED_TRACE(p.string());
    expectPlot(p, options);
  }
  const std::string md = readAll(files.report);
  EXPECT_NE(md.find("peg-transfer"), std::string::npos);
  EXPECT_NE(md.find("seed 7"), std::string::npos);
  EXPECT_NE(md.find("1.000 s"), std::string::npos);
  EXPECT_NE(md.find("](prediction_iou.png)"), std::string::npos);
  EXPECT_NE(md.find("](tip_errors.png)"), std::string::npos);
  EXPECT_NE(md.find("](fps.png)"), std::string::npos);
  // Kinematics-only error is 9 mm in every frame.
  EXPECT_NE(md.find("| kinematics-only tip error (mm) | 9.00 | 9.00 | 9.00 | 9.00 | 180 |"),
            std::string::npos)
      << md;
  // No partial files left.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

TEST(Report, UnmeasuredQuantitiesAndEmptyRun) {
  const fs::path tmp = sarpd::testing::testDirectory();
  const auto f = frames(false);
  writeReport(tmp, summaryOf(f), f, runInfo());
  EXPECT_NE(readAll(tmp / "report.md").find("| tracking tip error (mm) | n/a |"),
            std::string::npos);
  // No frames at all: still a complete report with (empty) plots.
  const fs::path empty = tmp / "empty";
  writeReport(empty, summaryOf({}), {}, runInfo());
  EXPECT_FALSE(cv::imread((empty / "fps.png").string()).empty());
  EXPECT_TRUE(fs::exists(empty / "report.md"));
}

TEST(Report, UnwritableFolderThrowsNamingItAndLeavesNoReport) {
  const fs::path tmp = sarpd::testing::testDirectory();
  // A folder below a regular file can be neither created nor written (even by root).
  const fs::path blocker = tmp / "not_a_folder";
  std::ofstream(blocker) << "x";
  const fs::path dir = blocker / "report";
  const auto f = frames(true);
  try {
    writeReport(dir, summaryOf(f), f, runInfo());
    FAIL() << "expected sarpd::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  // Only the blocker itself is in the temp folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp), fs::directory_iterator{}), 1);
}

TEST(Report, OptionsValidate) {
  ReportOptions o;
  o.plot_width = 10;
  EXPECT_THROW(o.validate(), Error);
  try {
    o.validate();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ReportOptions.plot_width"), std::string::npos);
  }
}

TEST(MetricsJsonFile, WritesAtomicallyAndDeterministically) {
  const fs::path tmp = sarpd::testing::testDirectory();
  const auto f = frames(true);
  const nlohmann::json j = metricsJson(summaryOf(f), runInfo());
  writeMetricsJson(tmp / "a.json", j);
  writeMetricsJson(tmp / "b.json", metricsJson(summaryOf(frames(true)), runInfo()));
  const std::string a = readAll(tmp / "a.json");
  EXPECT_EQ(a, readAll(tmp / "b.json"));
  EXPECT_EQ(nlohmann::json::parse(a), j);
  EXPECT_EQ(a.back(), '\n');
  EXPECT_FALSE(fs::exists(tmp / "a.json.partial"));
  const fs::path bad = tmp / "a.json" / "c.json";  // below a regular file
  EXPECT_THROW(writeMetricsJson(bad, j), Error);
}

}  // namespace
}  // namespace sarpd::sim
