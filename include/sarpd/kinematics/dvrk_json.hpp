#pragma once

// Readers for dVRK's own kinematics files (sawIntuitiveResearchKit share/): JSON with // and /* */
// comments, lengths in m, angles in rad.
// - arm (share/kinematic/psm.json):   "DH": {"convention": "modified", "joints": [3 joints]}
// - tool (share/tool/*.json):          "DH" with 3 joints, "jaw": {"qmin", "qmax"},
//                                      "tooltip-offset" or "tooltip_offset" (4x4)
// - ECM (share/arm/ECM.json):         "DH": {"convention": "modified", "links": [4 links]}
// - older one-file-per-arm (share/psm-large-needle-driver.json): "DH": {"links": [6 or 7 links]}
//   with "convention" in each link, "tooltip-offset", and limits only in "tool-joint-limit"
//   (7 values, degrees and mm; the 7th is the jaw) if at all. A 7th link is the jaw's and is not
//   part of the chain.
// Each joint: "name" (optional), "alpha", "A", "theta", "D", "type" ("revolute"|"prismatic"),
// "offset", "qmin"/"qmax" (optional, both or neither). Values within 1e-4 of a multiple of pi/4
// in alpha, theta and revolute offsets are snapped to it, as dVRK's parser does (1.5708 is pi/2).
// Every problem throws sarpd::Error naming the file and the field, e.g.
//   "PSM.json: DH.joints[2].type: expected \"revolute\" or \"prismatic\", got \"slider\"".

#include <filesystem>

#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/psm.hpp>

namespace sarpd::kinematics {

[[nodiscard]] ArmDefinition readDvrkArmJson(const std::filesystem::path& file);
[[nodiscard]] ToolDefinition readDvrkToolJson(const std::filesystem::path& file);

struct DvrkPsmDefinition {
  ArmDefinition arm;
  ToolDefinition tool;
};
/// The older one-file-per-arm format, giving both the arm and the tool.
[[nodiscard]] DvrkPsmDefinition readDvrkPsmJson(const std::filesystem::path& file);

/// The ECM's 4 joints (yaw, pitch, insertion, roll); unnamed joints get those names. The
/// structure is Ecm's to check.
[[nodiscard]] EcmDefinition readDvrkEcmJson(const std::filesystem::path& file);

/// dVRK's pi/4 snapping: v itself unless it is within 1e-4 of k * pi/4.
[[nodiscard]] double snapToQuarterPi(double v);

}  // namespace sarpd::kinematics
