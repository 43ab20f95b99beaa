#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/study/trials_csv.hpp>

#include "line_error.hpp"

namespace sarpd::study {

namespace {

namespace fs = std::filesystem;

// Columns other than the error counts.
constexpr std::string_view kParticipant = "participant";
constexpr std::string_view kCondition = "condition";
constexpr std::string_view kTrial = "trial";
constexpr std::string_view kPractice = "practice";
constexpr std::string_view kCompletion = "completion_s";
constexpr std::string_view kStarted = "started_utc";

std::vector<std::string> canonicalColumns() {
  std::vector<std::string> columns{std::string(kParticipant), std::string(kCondition),
                                   std::string(kTrial), std::string(kPractice),
                                   std::string(kCompletion)};
  for (ErrorKind kind : kAllErrorKinds)
    columns.emplace_back(name(kind));
  columns.emplace_back(kStarted);
  return columns;
}

std::string_view trimmed(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t'; };
  while (!s.empty() && space(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && space(s.back()))
    s.remove_suffix(1);
  return s;
}

// The fields of one line. Unquoted fields are trimmed of spaces and tabs; a quoted field keeps
// its content exactly, "" standing for one quote, and may have spaces only outside its quotes.
std::vector<std::string> splitFields(std::string_view line, std::string_view file, int line_no) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
      ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        field += line[i++];
      }
      if (!closed)
        throw lineError(file, line_no, "",
                        fmt::format("field {}: unterminated quote", fields.size() + 1));
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
        ++i;
      if (i < line.size() && line[i] != ',')
        throw lineError(file, line_no, "",
                        fmt::format("field {}: text after the closing quote", fields.size() + 1));
    } else {
      const std::size_t end = std::min(line.find(',', i), line.size());
      const std::string_view raw = line.substr(i, end - i);
      if (raw.find('"') != std::string_view::npos)
        throw lineError(file, line_no, "",
                        fmt::format("field {}: a quote inside an unquoted field (quote the "
                                    "whole field and double the quote)",
                                    fields.size() + 1));
      field = std::string(trimmed(raw));
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

std::optional<long long> parseInteger(std::string_view s) {
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<double> parseNumber(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// A count column or the trial number: an integer >= minimum.
int parseCount(const std::string& text, long long minimum, std::string_view file, int line,
               std::string_view column) {
  const std::optional<long long> v = parseInteger(text);
  if (!v) throw lineError(file, line, column, fmt::format("\"{}\" is not an integer", text));
  if (*v < minimum)
    throw lineError(file, line, column,
                    fmt::format("{} is {}, expected {} or more", *v,
                                minimum == 0 ? "negative" : "too small", minimum));
  if (*v > 1'000'000'000)
    throw lineError(file, line, column, fmt::format("{} is implausibly large", *v));
  return static_cast<int>(*v);
}

// Quoted: commas and quotes, spaces the reader would trim, and a leading '#', which would make a
// row starting with the participant a comment.
bool needsQuotes(std::string_view s) {
  return s.find_first_of(",\"") != std::string_view::npos || s != trimmed(s) ||
         (!s.empty() && s.front() == '#');
}

std::string csvField(std::string_view s) {
  if (!needsQuotes(s)) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string joined(const std::vector<std::string>& columns) {
  std::string out;
  // Appended in steps: GCC 12 warns (-Wrestrict, falsely) about a literal + std::string.
  for (const std::string& c : columns) {
    if (!out.empty()) out += ',';
    out += c;
  }
  return out;
}

void checkWritable(const Trial& trial) {
  const auto text = [](std::string_view field, const std::string& value, bool may_be_empty) {
    if (!may_be_empty && value.empty())
      throw Error(fmt::format("Trial.{}: empty; a trials CSV row needs one", field));
    if (value.find_first_of("\r\n") != std::string::npos)
      throw Error(
          fmt::format("Trial.{}: \"{}\" has a line break, which the trials CSV cannot "
                      "hold",
                      field, value));
  };
  text(kParticipant, trial.participant, false);
  text(kCondition, trial.condition, false);
  text(kStarted, trial.started_utc, true);
  if (trial.trial < 1) throw Error(fmt::format("Trial.trial: {} is less than 1", trial.trial));
  if (!std::isfinite(trial.completion_s) || trial.completion_s < 0)
    throw Error(
        fmt::format("Trial.completion_s: {} is not a finite time >= 0", trial.completion_s));
  for (ErrorKind kind : kAllErrorKinds)
    if (trial.errors[index(kind)] < 0)
      throw Error(
          fmt::format("Trial.errors[{}]: {} is negative", name(kind), trial.errors[index(kind)]));
}

// The first line that is neither blank nor a comment, or nothing.
std::optional<std::string> firstContentLine(std::istream& in) {
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string_view t = trimmed(line);
    if (t.empty() || t.front() == '#') continue;
    return line;
  }
  return std::nullopt;
}

}  // namespace

std::string trialsCsvHeader() {
  return joined(canonicalColumns());
}

std::string trialCsvLine(const Trial& trial) {
  checkWritable(trial);
  // Full precision for the time, so that a written trial reads back equal.
  std::string line =
      fmt::format("{},{},{},{},{}", csvField(trial.participant), csvField(trial.condition),
                  trial.trial, trial.practice ? 1 : 0, trial.completion_s);
  for (ErrorKind kind : kAllErrorKinds)
    line += fmt::format(",{}", trial.errors[index(kind)]);
  line += ',';
  line += csvField(trial.started_utc);
  return line;
}

std::vector<Trial> parseTrialsCsv(std::string_view text, std::string_view file_name) {
  const std::vector<std::string> canonical = canonicalColumns();
  // Column index in the file of each canonical column; -1 when absent (started_utc only).
  std::vector<int> column_of(canonical.size(), -1);
  std::size_t field_count = 0;
  bool have_header = false;
  std::vector<Trial> trials;

  int line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trimmed(line);
    if (content.empty() || content.front() == '#') continue;

    const std::vector<std::string> fields = splitFields(line, file_name, line_no);
    if (!have_header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const auto it = std::find(canonical.begin(), canonical.end(), fields[i]);
        if (it == canonical.end())
          throw lineError(
              file_name, line_no, "",
              fmt::format("unknown column \"{}\" (the columns: {})", fields[i], joined(canonical)));
        const auto c = static_cast<std::size_t>(it - canonical.begin());
        if (column_of[c] >= 0)
          throw lineError(file_name, line_no, "",
                          fmt::format("column \"{}\" appears twice (fields {} and {})", fields[i],
                                      column_of[c] + 1, i + 1));
        column_of[c] = static_cast<int>(i);
      }
      for (std::size_t c = 0; c < canonical.size(); ++c)
        if (column_of[c] < 0 && canonical[c] != kStarted)
          throw lineError(file_name, line_no, "",
                          fmt::format("missing column \"{}\" in the header", canonical[c]));
      field_count = fields.size();
      have_header = true;
      continue;
    }

    if (fields.size() != field_count)
      throw lineError(
          file_name, line_no, "",
          fmt::format("{} fields, expected {} as in the header", fields.size(), field_count));
    const auto field = [&](std::string_view column) -> const std::string& {
      const auto c = static_cast<std::size_t>(
          std::find(canonical.begin(), canonical.end(), column) - canonical.begin());
      return fields[static_cast<std::size_t>(column_of[c])];
    };

    Trial trial;
    trial.line = line_no;
    trial.participant = field(kParticipant);
    if (trial.participant.empty()) throw lineError(file_name, line_no, kParticipant, "empty");
    trial.condition = field(kCondition);
    if (trial.condition.empty()) throw lineError(file_name, line_no, kCondition, "empty");
    trial.trial = parseCount(field(kTrial), 1, file_name, line_no, kTrial);
    const std::string& practice = field(kPractice);
    if (practice != "0" && practice != "1")
      throw lineError(file_name, line_no, kPractice, fmt::format("\"{}\" is not 0 or 1", practice));
    trial.practice = practice == "1";
    const std::string& time = field(kCompletion);
    const std::optional<double> seconds = parseNumber(time);
    if (!seconds)
      throw lineError(file_name, line_no, kCompletion, fmt::format("\"{}\" is not a number", time));
    if (!std::isfinite(*seconds) || *seconds < 0)
      throw lineError(file_name, line_no, kCompletion,
                      fmt::format("\"{}\" is not a finite time >= 0", time));
    trial.completion_s = *seconds;
    for (ErrorKind kind : kAllErrorKinds)
      trial.errors[index(kind)] = parseCount(field(name(kind)), 0, file_name, line_no, name(kind));
    if (column_of.back() >= 0) trial.started_utc = field(kStarted);
    trials.push_back(std::move(trial));
  }
  if (!have_header)
    throw Error::inFile(file_name, "",
                        fmt::format("no header row (expected: {})", trialsCsvHeader()));
  return trials;
}

std::vector<Trial> readTrialsCsv(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error::inFile(path.string(), "", "cannot open file");
  std::ostringstream os;
  os << in.rdbuf();
  return parseTrialsCsv(os.str(), path.string());
}

void appendTrialCsv(const fs::path& path, const Trial& trial) {
  const std::string line = trialCsvLine(trial);  // checks the trial before anything is written
  std::error_code ec;
  const bool existing = fs::exists(path, ec) && fs::file_size(path, ec) > 0 && !ec;
  bool write_header = !existing;
  bool needs_newline = false;
  if (existing) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error::inFile(path.string(), "", "cannot open file");
    const std::optional<std::string> header = firstContentLine(in);
    if (!header) {
      write_header = true;  // only comments so far
    } else if (splitFields(*header, path.string(), 0) != canonicalColumns()) {
      throw Error::inFile(path.string(), "",
                          fmt::format("cannot append: the header \"{}\" differs from \"{}\"",
                                      *header, trialsCsvHeader()));
    }
    in.clear();
    in.seekg(-1, std::ios::end);
    char last = '\n';
    if (in.get(last)) needs_newline = last != '\n';
  }
  std::ofstream out(path, std::ios::binary | std::ios::app);
  if (!out) throw Error::inFile(path.string(), "", "cannot open file for writing");
  if (needs_newline) out << '\n';
  if (write_header) out << trialsCsvHeader() << '\n';
  out << line << '\n';
  out.flush();
  if (!out) throw Error::inFile(path.string(), "", "write failed");
}

}  // namespace sarpd::study
