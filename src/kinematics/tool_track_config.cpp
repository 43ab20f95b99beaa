#include <cmath>
#include <string>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/common/file_storage.hpp>
#include <sarpd/kinematics/tool_track_config.hpp>

namespace sarpd::kinematics {

std::vector<ToolKeypoint> readToolTrackKeypoints(const std::filesystem::path& file,
                                                 std::string_view prefix) {
  const std::string name = file.string();
  const cv::FileStorage fs = openFileStorageForReading(file);
  std::vector<ToolKeypoint> out;
  for (const std::string_view key : toolTrackKeypointNames()) {
    const std::string field = fmt::format("{}{}", prefix, key);
    const cv::FileNode node = fs[field];
    if (node.empty()) throw Error::inFile(name, field, "missing");
    // "x y z" parses as a sequence of 3 numbers.
    Vec3 p_mm;
    bool ok = node.isSeq() && node.size() == 3;
    for (int i = 0; ok && i < 3; ++i) {
      const cv::FileNode value = node[i];
      ok = (value.isReal() || value.isInt()) && std::isfinite(value.real());
      if (ok) p_mm[i] = value.real();
    }
    if (!ok) throw Error::inFile(name, field, "expected 3 finite numbers (x y z in mm)");
    out.push_back(*keypointFromToolTrack(key, p_mm));
  }
  return out;
}

}  // namespace sarpd::kinematics
