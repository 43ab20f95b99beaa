#pragma once

// The study's errors in a trials CSV: "<file>:<line>: <field>: <problem>", the line part of the
// place as compilers write it. One definition for the reader and the analysis.

#include <string_view>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>

namespace sarpd::study {

/// `line` 1-based; `field` may be empty (the whole line is at fault).
[[nodiscard]] inline Error lineError(std::string_view file, int line, std::string_view field,
                                     std::string_view problem) {
  return Error::inFile(fmt::format("{}:{}", file, line), field, problem);
}

}  // namespace sarpd::study
