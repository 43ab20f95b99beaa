#pragma once

// The trials CSV: one row per trial of the user study (docs/study.md).
//
//   participant,condition,trial,practice,completion_s,touch_peg,...,knock_down_peg,started_utc
//
// A header row names the columns, in any order; every column but started_utc is required and
// unknown or repeated columns are errors. Lines starting with '#' and blank lines are skipped (they
// still count for line numbers). Fields may be double-quoted with "" for a quote (RFC 4180 without
// line breaks inside fields), so that names with commas work.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <sarpd/study/trial.hpp>

namespace sarpd::study {

/// The header appendTrialCsv writes (no line break): the columns in their canonical order.
[[nodiscard]] std::string trialsCsvHeader();

/// The trial as one CSV line in trialsCsvHeader()'s order (no line break); fields with a comma,
/// a quote or surrounding spaces are quoted. sarpd::Error when the trial cannot be written so
/// that it reads back (empty participant or condition, a line break in a field, a negative or
/// non-finite time, negative counts).
[[nodiscard]] std::string trialCsvLine(const Trial& trial);

/// The trials of a CSV text, in file order, each with its line. Every problem is one sarpd::Error
/// "<file_name>:<line>: <column>: <problem>", e.g.
/// `trials.csv:7: completion_s: "12,5" is not a number`.
[[nodiscard]] std::vector<Trial> parseTrialsCsv(std::string_view text, std::string_view file_name);

/// parseTrialsCsv of the file's content (messages name the path); sarpd::Error when it cannot be
/// read.
[[nodiscard]] std::vector<Trial> readTrialsCsv(const std::filesystem::path& path);

/// Appends the trial as one line, writing the header first when the file is new or empty.
/// sarpd::Error, and nothing written, when the file's header differs from trialsCsvHeader() or
/// the trial cannot be written (see trialCsvLine).
void appendTrialCsv(const std::filesystem::path& path, const Trial& trial);

}  // namespace sarpd::study
