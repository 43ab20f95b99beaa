// The da Vinci tool-tracking data's OpenCV FileStorage files (data/davinci-tooltrack): the first
// byte picks the file, the rest is its text:
//   0: tool_config.xml (the tools' keypoints), read for the "psm1_" tool;
//   1: a recorded arm's kinematics (sim-PSM<n>-*.xml), with the shipped hand-eye file;
//   2: the hand-eye file (out_handeye_data.xml), with a shipped (cut) kinematics file.
#include <cmath>

#include <sarpd/kinematics/tool_track_config.hpp>
#include <sarpd/sim/davinci_recording.hpp>

#include "support/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  if (size == 0) return 0;
  const std::string_view text = fz::asText(data + 1, size - 1);
  const int which = data[0] % 3;
  fz::expectOnlySarpdErrors([&] {
    if (which == 0) {
      const auto file = fz::writeScratchFile("tool_config.xml", text);
      for (const auto& k : sarpd::kinematics::readToolTrackKeypoints(file, "psm1_"))
        fz::check(k.p_link.allFinite(), "keypoints are finite");
      return;
    }
    const auto kinematics = which == 1 ? fz::writeScratchFile("kinematics.xml", text)
                                       : fz::dataDir("tooltrack_files") / "kinematics.xml";
    const auto handeye = which == 2 ? fz::writeScratchFile("handeye.xml", text)
                                    : fz::dataDir("tooltrack_files") / "handeye.xml";
    const sarpd::sim::DavinciRecording r =
        sarpd::sim::readDavinciRecording(kinematics, handeye, "psm1");
    fz::check(r.T_cam_base.matrix().allFinite(), "the hand-eye is finite");
    for (const auto& T : r.T_base_tip)
      fz::check(T.matrix().allFinite(), "poses are finite");
  });
  return 0;
}
