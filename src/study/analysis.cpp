#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/study/analysis.hpp>
#include <sarpd/study/box_plot.hpp>

#include "line_error.hpp"

namespace sarpd::study {

namespace {

namespace fs = std::filesystem;

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  // Appended in steps: GCC 12 warns (-Wrestrict, falsely) about a literal + std::string.
  for (const std::string& s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

MeanSd meanSd(const std::vector<double>& values) {
  return {mean(values), sampleStandardDeviation(values)};
}

// A markdown table cell: a '|' in a name would end the cell.
std::string cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string pm(const MeanSd& v) {
  return fmt::format("{:.1f} ± {:.1f}", v.mean, v.sd);
}

// p (and t) in scientific notation to 3 significant digits.
std::string sci(double v) {
  return fmt::format("{:.2e}", v);
}

// JSON has no infinity: an infinite t (all differences equal) is written as null.
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json testJson(const PairedTTest& t) {
  return {{"n", t.n},
          {"mean_difference", t.mean_difference},
          {"sd_difference", t.sd_difference},
          {"t", number(t.t)},
          {"df", t.df},
          {"p", t.p_two_sided},
          {"significant_0_05", t.p_two_sided < 0.05}};
}

nlohmann::json statsJson(const StudyAnalysis& a) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const ConditionSummary& c : a.conditions)
    conditions.push_back(
        {{"condition", c.condition},
         {"label", c.label},
         {"n", c.n},
         {"weighted_error", {{"mean", c.weighted_error.mean}, {"sd", c.weighted_error.sd}}},
         {"completion_s", {{"mean", c.completion_s.mean}, {"sd", c.completion_s.sd}}}});
  nlohmann::json pairs = nlohmann::json::array();
  for (const PairComparison& p : a.pairs)
    pairs.push_back({{"condition_a", p.condition_a},
                     {"condition_b", p.condition_b},
                     {"weighted_error", testJson(p.weighted_error)},
                     {"completion_s", testJson(p.completion_s)},
                     {"completion_relative_change", p.completion_relative_change}});
  nlohmann::json trials = nlohmann::json::array();
  for (const TrialResult& t : a.trials)
    trials.push_back({{"participant", t.participant},
                      {"condition", t.condition},
                      {"trial", t.trial},
                      {"line", t.line},
                      {"weighted_error", t.weighted_error},
                      {"completion_s", t.completion_s}});
  return {{"test", "two-sided paired t-test, participants matched by name, difference a - b"},
          {"participants", a.participants},
          {"conditions", conditions},
          {"pairs", pairs},
          {"trials", trials}};
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error::inFile(path.string(), "", "cannot open for writing");
  out << bytes;
  out.flush();
  if (!out) throw Error::inFile(path.string(), "", "write failed");
}

const ConditionSummary& summaryOf(const StudyAnalysis& a, const std::string& condition) {
  return *std::find_if(a.conditions.begin(), a.conditions.end(),
                       [&](const ConditionSummary& c) { return c.condition == condition; });
}

}  // namespace

void AnalysisOptions::validate() const {
  if (conditions.empty()) throw Error::inOptions("AnalysisOptions", "conditions", "empty");
  std::set<std::string, std::less<>> seen;
  for (const std::string& c : conditions) {
    if (c.empty()) throw Error::inOptions("AnalysisOptions", "conditions", "an empty condition");
    if (!seen.insert(c).second)
      throw Error::inOptions("AnalysisOptions", "conditions",
                             fmt::format("\"{}\" appears twice", c));
  }
}

std::string AnalysisOptions::label(std::string_view condition) const {
  const auto it = labels.find(condition);
  return it == labels.end() ? std::string(condition) : it->second;
}

StudyAnalysis analyzeTrials(const std::vector<Trial>& trials, const AnalysisOptions& options) {
  options.validate();
  StudyAnalysis a;
  std::map<std::string, int, std::less<>> first_line;  // participant -> first line
  // (participant, condition) -> the recorded trial
  std::map<std::pair<std::string, std::string>, const Trial*> recorded;
  std::set<std::string, std::less<>> present;  // conditions with recorded trials
  for (const Trial& t : trials) {
    if (std::find(options.conditions.begin(), options.conditions.end(), t.condition) ==
        options.conditions.end())
      throw lineError(options.file_name, t.line, "",
                      fmt::format("unknown condition \"{}\" (known: {})", t.condition,
                                  joined(options.conditions)));
    if (first_line.emplace(t.participant, t.line).second) a.participants.push_back(t.participant);
    if (t.practice) continue;
    const auto [it, inserted] = recorded.emplace(std::pair{t.participant, t.condition}, &t);
    if (!inserted)
      throw lineError(options.file_name, t.line, "",
                      fmt::format("participant {} has two recorded trials in condition {} (lines "
                                  "{} and {}); mark one practice (practice = 1) or remove it",
                                  t.participant, t.condition, it->second->line, t.line));
    present.insert(t.condition);
    a.trials.push_back(
        {t.participant, t.condition, t.trial, t.line, weightedError(t), t.completion_s});
  }
  if (a.trials.empty())
    throw Error::inFile(options.file_name, "", "no recorded trials (every row is practice)");
  for (const std::string& p : a.participants)
    for (const std::string& c : options.conditions)
      if (present.contains(c) && !recorded.contains({p, c}))
        throw lineError(
            options.file_name, first_line.at(p), "",
            fmt::format("unpaired participant {}: no recorded trial in condition {}", p, c));
  if (a.participants.size() < 2)
    throw Error::inFile(options.file_name, "",
                        fmt::format("recorded trials of {} participant; the statistics need 2 or "
                                    "more",
                                    a.participants.size()));

  for (const std::string& c : options.conditions) {
    if (!present.contains(c)) continue;
    ConditionSummary s;
    s.condition = c;
    s.label = options.label(c);
    for (const std::string& p : a.participants) {
      const Trial& t = *recorded.at({p, c});
      s.weighted_errors.push_back(weightedError(t));
      s.completion_times_s.push_back(t.completion_s);
    }
    s.n = a.participants.size();
    s.weighted_error = meanSd(s.weighted_errors);
    s.completion_s = meanSd(s.completion_times_s);
    a.conditions.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < a.conditions.size(); ++i)
    for (std::size_t j = i + 1; j < a.conditions.size(); ++j) {
      const ConditionSummary& ca = a.conditions[i];
      const ConditionSummary& cb = a.conditions[j];
      PairComparison p;
      p.condition_a = ca.condition;
      p.condition_b = cb.condition;
      p.weighted_error = pairedTTest(ca.weighted_errors, cb.weighted_errors);
      p.completion_s = pairedTTest(ca.completion_times_s, cb.completion_times_s);
      p.completion_relative_change =
          (cb.completion_s.mean - ca.completion_s.mean) / ca.completion_s.mean;
      a.pairs.push_back(std::move(p));
    }
  return a;
}

std::string studySummaryMarkdown(const StudyAnalysis& a) {
  std::string md = "# Peg-transfer user study\n\n";
  md += fmt::format("{} participants, {} recorded trials (practice trials left out).\n\n",
                    a.participants.size(), a.trials.size());
  md += "## Table III: mean ± sample standard deviation\n\n";
  md += "| condition | n | weighted error | completion time (s) |\n| --- | --- | --- | --- |\n";
  for (const ConditionSummary& c : a.conditions)
    md += fmt::format("| {} | {} | {} | {} |\n", cell(c.label), c.n, pm(c.weighted_error),
                      pm(c.completion_s));
  md += "\n## Paired t-tests\n\n";
  md +=
      "Test: two-sided paired t-test of a against b (participants matched by name, "
      "differences a - b, df = n - 1), significant when p < 0.05; t and p in scientific "
      "notation to 3 significant digits.\n\n";
  md += "| a | b | measure | mean difference | t | df | p | p < 0.05 | change of mean time |\n";
  md += "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const PairComparison& p : a.pairs) {
    const std::string la = cell(summaryOf(a, p.condition_a).label);
    const std::string lb = cell(summaryOf(a, p.condition_b).label);
    const auto row = [&](std::string_view measure, const PairedTTest& t, std::string_view change) {
      md += fmt::format("| {} | {} | {} | {:.3g} | {} | {} | {} | {} | {} |\n", la, lb, measure,
                        t.mean_difference, std::isfinite(t.t) ? sci(t.t) : fmt::format("{}", t.t),
                        t.df, sci(t.p_two_sided), t.p_two_sided < 0.05 ? "yes" : "no", change);
    };
    row("weighted error", p.weighted_error, "");
    row("completion time", p.completion_s,
        fmt::format("{:+.1f} %", 100.0 * p.completion_relative_change));
  }
  md += "\n## Trials\n\n";
  md += "| participant | condition | trial | line | weighted error | completion time (s) |\n";
  md += "| --- | --- | --- | --- | --- | --- |\n";
  for (const TrialResult& t : a.trials)
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", cell(t.participant), cell(t.condition),
                      t.trial, t.line, t.weighted_error, t.completion_s);
  md +=
      "\nBox plots (Fig. 7): weighted_error.png, completion_time.png. Boxes span the quartiles "
      "(linear interpolation, type 7), the line is the median, whiskers reach the furthest "
      "value within 1.5 IQR, points beyond are outliers.\n";
  return md;
}

void writeStudyOutputs(const StudyAnalysis& a, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error::inFile(dir.string(), "", "cannot create the output directory");
  writeFile(dir / "summary.md", studySummaryMarkdown(a));
  writeFile(dir / "stats.json", statsJson(a).dump(2) + "\n");
  BoxPlot errors{"Weighted error", "weighted error (Table I)", {}, {}};
  BoxPlot times{"Time to complete task", "completion time (s)", {}, {}};
  for (const ConditionSummary& c : a.conditions) {
    errors.labels.push_back(c.label);
    errors.values.push_back(c.weighted_errors);
    times.labels.push_back(c.label);
    times.values.push_back(c.completion_times_s);
  }
  writeFile(dir / "weighted_error.png", renderBoxPlotPng(errors));
  writeFile(dir / "completion_time.png", renderBoxPlotPng(times));
}

}  // namespace sarpd::study
