// The user study's trials CSV (docs/study.md), as `sarpd study analyze` reads it. Every trial
// it returns has a participant, a condition, a finite time and error counts of at least 0, and
// writes back to a line that parses to the same trial.
#include <cmath>

#include <sarpd/study/trials_csv.hpp>

#include "support/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  namespace st = sarpd::study;
  fz::expectOnlySarpdErrors([&] {
    const std::vector<st::Trial> trials = st::parseTrialsCsv(fz::asText(data, size), "fuzz.csv");
    for (const st::Trial& t : trials) {
      fz::check(!t.participant.empty() && !t.condition.empty(), "participant and condition");
      fz::check(std::isfinite(t.completion_s) && t.completion_s >= 0.0, "completion_s");
      for (const int n : t.errors)
        fz::check(n >= 0, "error counts are >= 0");
      const std::vector<st::Trial> again =
          st::parseTrialsCsv(st::trialsCsvHeader() + "\n" + st::trialCsvLine(t) + "\n", "again");
      fz::check(again.size() == 1, "a trial writes one line");
      fz::check(again[0].participant == t.participant && again[0].condition == t.condition &&
                    again[0].trial == t.trial && again[0].practice == t.practice &&
                    again[0].errors == t.errors && again[0].started_utc == t.started_utc,
                "a trial reads back as written");
    }
  });
  return 0;
}
