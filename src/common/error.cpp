#include <fmt/format.h>

#include <sarpd/common/error.hpp>

namespace sarpd {

Error Error::inFile(std::string_view file, std::string_view field, std::string_view problem) {
  if (field.empty()) return Error(fmt::format("{}: {}", file, problem));
  return Error(fmt::format("{}: {}: {}", file, field, problem));
}

Error Error::inOptions(std::string_view options_type, std::string_view field,
                       std::string_view problem) {
  return Error(fmt::format("{}.{}: {}", options_type, field, problem));
}

}  // namespace sarpd
