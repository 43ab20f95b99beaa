#pragma once

// Reader for the tool keypoint file of the recorded da Vinci data
// (data/davinci-tooltrack/tool_config.xml, OpenCV FileStorage XML): per tool prefix (lnd_, mcs_,
// pgrasp_, mbf_, cf_, rts_) 16 keypoints in mm on the shaft, the clevis ("logo") and the tip, in
// the tracker's part frames. They come back in metres on our links (tool_geometry.hpp says how
// the frames relate).

#include <filesystem>
#include <string_view>
#include <vector>

#include <sarpd/kinematics/tool_geometry.hpp>

namespace sarpd::kinematics {

/// Throws sarpd::Error naming the file and the key for a missing file, a missing key or a value
/// that is not 3 finite numbers.
[[nodiscard]] std::vector<ToolKeypoint> readToolTrackKeypoints(const std::filesystem::path& file,
                                                               std::string_view prefix);

}  // namespace sarpd::kinematics
