#pragma once

// What a tool looks like, for rendering and tracking: its parts (which link each belongs to, a
// parametric shape in metres that the renderer turns into triangles, an optional mesh file) and
// named keypoints on the links.
//
// Part frames are the link frames of psm_frames.hpp:
// - shaft on "roll" (frame 4): origin at the wrist-pitch axis, z along the shaft towards the tip,
//   y = the wrist-pitch axis. The shaft tube runs along -z.
// - clevis on "wrist_pitch" (frame 5): origin on the pitch axis, x towards the wrist-yaw axis
//   (which it meets at x = a6), y = the wrist-yaw axis, z = the pitch axis.
// - jaws on "jaw_1"/"jaw_2": origin on the yaw axis, z along the jaw, x = the yaw (opening) axis.
//
// The recorded tracker data (data/davinci-tooltrack/tool_config.xml, Ye et al. 2016) gives its
// keypoints in mm in the da Vinci API frames J4 (shaft), J5 (clevis, "logo") and E (tip). Those
// relate to ours by a fixed rotation and no translation:
//   T_roll_J4 = T_wristpitch_J5 = [0 -1 0; 0 0 1; -1 0 0],   T_tip_E = identity,
// i.e. J4's x runs up the shaft (-z4) and its z is the pitch axis; J5's x is minus the pitch axis,
// its -y points to the yaw axis (9.1 mm for the needle driver) and its z is the yaw axis.
// tool_track_config_test.cpp checks this against the recorded J4/J5/E poses.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <sarpd/kinematics/psm_frames.hpp>

namespace sarpd::kinematics {

/// The shaft tube: a cylinder about the roll frame's z axis from z = distal_z - length to distal_z.
struct ShaftShape {
  double radius = 0.004;  ///< 8 mm instruments
  double length = 0.35;
  double distal_z = 0.0;  ///< the tube ends at the pitch pins
};

/// The clevis (wrist body between the pitch and yaw axes), a rounded block in the wrist-pitch frame
/// from x = x_begin to x_end, width_yaw along the yaw axis (y) and width_pitch along the pitch
/// axis (z).
struct ClevisShape {
  double x_begin = -0.0025;
  double x_end = 0.0106;
  double width_yaw = 0.0068;
  double width_pitch = 0.0075;
};

/// One jaw in its own frame: from the yaw axis (z = 0) to the tip (z = length), tapering from
/// base_width to tip_width along x (the yaw axis); `thickness` along y on the side `side` (+1: the
/// jaw body lies at y >= 0, -1: y <= 0), so the two closed jaws meet at y = 0.
struct JawShape {
  double length = 0.0102;
  double base_width = 0.003;
  double tip_width = 0.0015;
  double thickness = 0.0013;
  double side = 1.0;
};

using PartShape = std::variant<ShaftShape, ClevisShape, JawShape>;

/// A mesh file (STL/OBJ/DAE) for a part; vertices p_link = T_link_mesh * (scale * p_file).
struct MeshRef {
  std::filesystem::path path;
  Pose T_link_mesh = Pose::Identity();
  double scale = 1.0;  ///< 0.001 for meshes in mm
};

struct ToolPart {
  std::string name;  ///< "shaft", "clevis", "jaw_1", "jaw_2"
  PsmLink link = PsmLink::kRoll;
  PartShape shape;
  std::optional<MeshRef> mesh;  ///< drawn instead of the parametric shape when present
};

/// A named point fixed on a link (p_link in metres, in that link's frame).
struct ToolKeypoint {
  std::string name;
  PsmLink link = PsmLink::kTip;
  Vec3 p_link = Vec3::Zero();
};

struct ToolGeometry {
  std::vector<ToolPart> parts;
  std::vector<ToolKeypoint> keypoints;

  /// The part of that name, or nullptr.
  [[nodiscard]] const ToolPart* part(std::string_view name) const;
  /// The keypoints on one link (the keypoints of the part drawn there).
  [[nodiscard]] std::vector<ToolKeypoint> keypointsOn(PsmLink link) const;
};

/// Dimensions of the default parametric model (8 mm shaft, clevis, two jaws).
struct ParametricToolDims {
  double a6 = 0.0091;          ///< pitch-to-yaw distance: the clevis reaches just past it
  double jaw_length = 0.0102;  ///< yaw axis to jaw tip
};

/// Shaft on "roll", clevis on "wrist_pitch", jaws on "jaw_1"/"jaw_2", with keypoints "jaw_1_tip"
/// and "jaw_2_tip" at jaw_length on each jaw (no tracker keypoints).
[[nodiscard]] ToolGeometry parametricToolGeometry(const ParametricToolDims& dims);

/// The link a tool_config.xml keypoint (name without the tool prefix, e.g. "shaft_pivot_flat") sits
/// on, and its position there in metres, from the tracker's value in mm in its own part frame (see
/// the file comment). Empty for names that are not the tracker's.
[[nodiscard]] std::optional<ToolKeypoint> keypointFromToolTrack(std::string_view name,
                                                                const Vec3& p_part_mm);

/// The names tool_config.xml gives every tool (after its prefix), in file order.
[[nodiscard]] std::span<const std::string_view> toolTrackKeypointNames();

struct BaseKeypoint {
  std::string name;
  PsmLink link = PsmLink::kTip;
  Vec3 p_base = Vec3::Zero();
};

/// Every keypoint of `geometry` in the base frame of `fk`.
[[nodiscard]] std::vector<BaseKeypoint> keypointsInBase(const ToolGeometry& geometry,
                                                        const PsmFk& fk);

}  // namespace sarpd::kinematics
