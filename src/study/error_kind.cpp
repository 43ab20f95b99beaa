#include <sarpd/study/error_kind.hpp>

namespace sarpd::study {

namespace {

struct KindInfo {
  int weight;
  std::string_view name;
  std::string_view description;
};

// Paper Table I, row by row.
constexpr std::array<KindInfo, kErrorKindCount> kInfo{{
    {1, "touch_peg", "Touch peg"},
    {2, "touch_ground", "Touch ground"},
    {2, "stretch_handoff", "Stretch ring during handoff for a second or less"},
    {3, "drop_ring", "Drop ring"},
    {4, "stretch_on_peg", "Stretch ring on peg for a second or less"},
    {4, "stretch_extra_s", "Stretch ring for an additional second"},
    {10, "move_peg", "Stretch/move peg"},
    {20, "knock_down_peg", "Knock down peg"},
}};

}  // namespace

int weight(ErrorKind kind) {
  return kInfo[index(kind)].weight;
}

std::string_view name(ErrorKind kind) {
  return kInfo[index(kind)].name;
}

std::string_view description(ErrorKind kind) {
  return kInfo[index(kind)].description;
}

std::optional<ErrorKind> errorKindNamed(std::string_view name) {
  for (ErrorKind kind : kAllErrorKinds)
    if (kInfo[index(kind)].name == name) return kind;
  return std::nullopt;
}

int weightedError(const ErrorCounts& counts) {
  int sum = 0;
  for (ErrorKind kind : kAllErrorKinds)
    sum += counts[index(kind)] * weight(kind);
  return sum;
}

}  // namespace sarpd::study
