// dVRK's arm, kinematic and tool JSON files (`sarpd kinematics --arm-json/--tool-json`). The
// first byte picks the reader (0: a PSM's arm file, 1: a kinematic chain, 2: a tool), the rest
// is the file. What a reader returns has finite DH parameters and jaw limits in order.
#include <cmath>

#include <sarpd/kinematics/dvrk_json.hpp>

#include "support/fuzz_support.hpp"

namespace {

template <typename Joints>
void checkJoints(const Joints& joints) {
  for (const auto& j : joints)
    sarpd::fuzz::check(std::isfinite(j.a) && std::isfinite(j.alpha) && std::isfinite(j.d) &&
                           std::isfinite(j.theta) && std::isfinite(j.offset),
                       "DH parameters are finite");
}

void checkTool(const sarpd::kinematics::ToolDefinition& tool) {
  checkJoints(tool.joints);
  sarpd::fuzz::check(tool.T_wristyaw_tip.matrix().allFinite(), "the tool-tip offset is finite");
  sarpd::fuzz::check(tool.jaw_min <= tool.jaw_max, "jaw_min <= jaw_max");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  namespace k = sarpd::kinematics;
  if (size == 0) return 0;
  const auto file = fz::writeScratchFile("dvrk.json", fz::asText(data + 1, size - 1));
  fz::expectOnlySarpdErrors([&] {
    switch (data[0] % 3) {
      case 0: {
        const k::DvrkPsmDefinition psm = k::readDvrkPsmJson(file);
        checkJoints(psm.arm.joints);
        checkTool(psm.tool);
        break;
      }
      case 1:
        checkJoints(k::readDvrkArmJson(file).joints);
        break;
      default:
        checkTool(k::readDvrkToolJson(file));
        break;
    }
  });
  return 0;
}
