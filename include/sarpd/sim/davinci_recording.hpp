#pragma once

// The recorded da Vinci motion of data/davinci-tooltrack/ (Ye et al., MICCAI 2016; BSD-3): per arm
// 373 frames of the end-effector pose in the arm base, the wrist frames J4 and J5 and the jaw
// opening, plus the hand-eye of both arms. The files are OpenCV FileStorage XML in millimetres;
// everything here is in metres. The recording has no time stamps: DavinciReplayOptions says at
// which rate the frames are played (docs/operator.md).

#include <filesystem>
#include <string_view>
#include <vector>

#include <sarpd/geometry/types.hpp>

namespace sarpd::sim {

using geometry::Pose;

struct DavinciRecording {
  std::string arm_key;                 ///< "psm1" or "psm2"
  std::vector<Pose> T_base_tip;        ///< bHe_poses: the end effector (dVRK's tip) in the arm base
  std::vector<Pose> T_base_J4;         ///< J4_poses (the tracker's frame on the roll link)
  std::vector<Pose> T_base_J5;         ///< J5_poses (on the wrist-pitch link)
  std::vector<double> jaw;             ///< jaws (rad)
  Pose T_cam_base = Pose::Identity();  ///< inverse of bHc_<arm_key> (the left camera in the base)

  [[nodiscard]] std::size_t size() const { return T_base_tip.size(); }
};

/// Reads one arm: `kinematics_file` is sim-PSM<n>-*.xml, `handeye_file` out_handeye_data.xml,
/// `arm_key` "psm1" or "psm2" (selects bHc_psm1 / bHc_psm2). Throws sarpd::Error "<file>: <field>:
/// <problem>" for a missing or malformed file, a missing field, a matrix that is not 4x4, a
/// rotation that is not one, frame counts that disagree, or an unknown arm_key.
[[nodiscard]] DavinciRecording readDavinciRecording(const std::filesystem::path& kinematics_file,
                                                    const std::filesystem::path& handeye_file,
                                                    std::string_view arm_key);

}  // namespace sarpd::sim
