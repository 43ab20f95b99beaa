// `sarpd study analyze TRIALS.csv --out DIR [--conditions a,b,c]`: the user study's analysis
// (paper §IV): Table III, the paired t-tests and the box plots of Fig. 7 from a trials CSV
// (docs/study.md). Writes DIR/summary.md, DIR/stats.json, DIR/weighted_error.png and
// DIR/completion_time.png, and prints Table III and the p-values.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/study/analysis.hpp>
#include <sarpd/study/trials_csv.hpp>

#include "commands.hpp"

namespace sarpd::apps {

namespace {

struct AnalyzeArgs {
  std::string trials;
  std::string out;
  std::vector<std::string> conditions;
};

void analyze(const AnalyzeArgs& args) {
  study::AnalysisOptions options;
  if (!args.conditions.empty()) options.conditions = args.conditions;
  options.file_name = args.trials;
  try {
    options.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("--conditions: {}", e.what()));
  }
  const std::vector<study::Trial> trials = study::readTrialsCsv(args.trials);
  const study::StudyAnalysis analysis = study::analyzeTrials(trials, options);
  study::writeStudyOutputs(analysis, args.out);

  std::string text =
      fmt::format("{}: {} participants, {} recorded trials ({} rows)\n", args.trials,
                  analysis.participants.size(), analysis.trials.size(), trials.size());
  for (const study::ConditionSummary& c : analysis.conditions)
    text += fmt::format(
        "  {:<20} n {:>3}  weighted error {:.1f} ± {:.1f}  time {:.1f} ± {:.1f} s\n", c.label, c.n,
        c.weighted_error.mean, c.weighted_error.sd, c.completion_s.mean, c.completion_s.sd);
  for (const study::PairComparison& p : analysis.pairs)
    text += fmt::format("  {} vs {}: weighted error p = {:.2e}, time p = {:.2e} ({:+.1f} %)\n",
                        p.condition_a, p.condition_b, p.weighted_error.p_two_sided,
                        p.completion_s.p_two_sided, 100.0 * p.completion_relative_change);
  text += fmt::format("wrote {}/summary.md, stats.json, weighted_error.png, completion_time.png\n",
                      args.out);
  std::fputs(text.c_str(), stdout);
}

}  // namespace

void addStudyCommands(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "the peg-transfer user study (docs/study.md)");
  study->require_subcommand(1);
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* sub = study->add_subcommand(
      "analyze",
      "Table III, paired t-tests and box plots (Fig. 7) of a trials CSV (docs/study.md)");
  sub->add_option("trials", args->trials, "trials CSV (docs/study.md)")->required();
  sub->add_option("--out", args->out, "output directory (created when missing)")->required();
  sub->add_option("--conditions", args->conditions,
                  "conditions in table order, comma-separated (default: "
                  "no-sarpd-d0,no-sarpd-d1,sarpd-d1)")
      ->delimiter(',');
  sub->callback([args] { analyze(*args); });
}

}  // namespace sarpd::apps
