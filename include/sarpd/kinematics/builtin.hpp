#pragma once

// Arms and tools that need no files, with the values of dVRK's share/ files and docs/kinematics.md.

#include <string>
#include <string_view>
#include <vector>

#include <sarpd/kinematics/psm.hpp>

namespace sarpd::kinematics {

/// "PSM-Classic", "PSM-Si".
[[nodiscard]] std::vector<std::string> builtinArmNames();
/// Short names: "LND400006", "LND420006", "PGF400093", "MBF400172".
[[nodiscard]] std::vector<std::string> builtinToolNames();
/// dVRK's spellings that builtinTool() accepts too, e.g. "LARGE_NEEDLE_DRIVER_400006" and
/// "LARGE_NEEDLE_DRIVER:400006" for "LND400006".
[[nodiscard]] std::vector<std::string> builtinToolAliases(std::string_view short_name);

/// Throws sarpd::Error listing the valid names when `name` is not one of them.
[[nodiscard]] ArmDefinition builtinArm(std::string_view name);
[[nodiscard]] ToolDefinition builtinTool(std::string_view name);
/// The tool a built-in arm is paired with by default (Classic: LND400006, Si: LND420006).
[[nodiscard]] std::string defaultToolFor(std::string_view arm_name);

/// The short name of a built-in tool given any of its spellings, or empty.
[[nodiscard]] std::string builtinToolShortName(std::string_view name);

}  // namespace sarpd::kinematics
