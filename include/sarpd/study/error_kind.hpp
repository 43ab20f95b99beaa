#pragma once

// The errors of the peg-transfer task and their weights (paper Table I). The simulator's task
// (sim/peg_transfer_task.hpp) detects them, the viewer counts them per trial, the trials CSV
// stores one count column per kind and `sarpd study analyze` weighs them.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace sarpd::study {

enum class ErrorKind : std::size_t {
  kTouchPeg = 0,        ///< a tool touches a peg: 1
  kTouchGround,         ///< a tool touches the board: 2
  kStretchHandoff,      ///< ring stretched between the jaws in a hand-off, a second or less: 2
  kDropRing,            ///< ring let go away from a peg (or pulled out of a grasp): 3
  kStretchOnPeg,        ///< ring pulled against its peg, a second or less: 4
  kStretchExtraSecond,  ///< each further second of either stretch: 4
  kMovePeg,             ///< a peg stretched or moved: 10
  kKnockDownPeg,        ///< a peg knocked down: 20
};
inline constexpr std::size_t kErrorKindCount = 8;

/// Every kind, in Table I's order.
inline constexpr std::array<ErrorKind, kErrorKindCount> kAllErrorKinds{
    ErrorKind::kTouchPeg, ErrorKind::kTouchGround,  ErrorKind::kStretchHandoff,
    ErrorKind::kDropRing, ErrorKind::kStretchOnPeg, ErrorKind::kStretchExtraSecond,
    ErrorKind::kMovePeg,  ErrorKind::kKnockDownPeg};

[[nodiscard]] constexpr std::size_t index(ErrorKind kind) {
  return static_cast<std::size_t>(kind);
}

/// Table I's weight of one error of this kind.
[[nodiscard]] int weight(ErrorKind kind);
/// The kind's name in files (the trials CSV's column): "touch_peg", "touch_ground",
/// "stretch_handoff", "drop_ring", "stretch_on_peg", "stretch_extra_s", "move_peg",
/// "knock_down_peg".
[[nodiscard]] std::string_view name(ErrorKind kind);
/// Table I's wording, e.g. "Stretch ring during handoff for a second or less".
[[nodiscard]] std::string_view description(ErrorKind kind);
/// The kind of a file name, or nothing.
[[nodiscard]] std::optional<ErrorKind> errorKindNamed(std::string_view name);

/// How many errors of each kind, indexed by index(kind).
using ErrorCounts = std::array<int, kErrorKindCount>;
/// The sum of count x weight (the paper's weighted error).
[[nodiscard]] int weightedError(const ErrorCounts& counts);

}  // namespace sarpd::study
