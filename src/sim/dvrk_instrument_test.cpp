#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/tool_placement.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/sim/dvrk_instrument.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;
using geometry::Vec3;

fs::path dvrkModelDir() {
  return shippedDataDir() / "dvrk-model";
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `urdf` without its XML comments.
std::string withoutComments(std::string urdf) {
  for (std::size_t begin = urdf.find("<!--"); begin != std::string::npos;
       begin = urdf.find("<!--", begin)) {
    const std::size_t end = urdf.find("-->", begin);
    urdf.erase(begin, end == std::string::npos ? std::string::npos : end + 3 - begin);
  }
  return urdf;
}

/// The text of `<link name="${prefix}LINK">` up to its `</link>`; empty when there is none.
std::string linkBlock(const std::string& urdf, const std::string& link) {
  const std::size_t begin = urdf.find("<link name=\"${prefix}" + link + "\">");
  if (begin == std::string::npos) return {};
  const std::size_t end = urdf.find("</link>", begin);
  return urdf.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

/// The numbers of attribute `name="..."` in `element`.
std::vector<double> attributeNumbers(const std::string& element, const std::string& name) {
  const std::size_t begin = element.find(name + "=\"");
  if (begin == std::string::npos) return {};
  const std::size_t first = begin + name.size() + 2;
  std::istringstream values(element.substr(first, element.find('"', first) - first));
  std::vector<double> out;
  double v = 0.0;
  while (values >> v)
    out.push_back(v);
  return out;
}

/// The <visual><origin> of `link` in dvrk_model's URDF text (comments removed): xyz then rpy.
std::vector<double> urdfVisualOrigin(const std::string& urdf, const std::string& link) {
  const std::string block = linkBlock(withoutComments(urdf), link);
  const std::size_t visual = block.find("<visual>");
  if (visual == std::string::npos) return {};
  const std::size_t origin = block.find("<origin", visual);
  if (origin == std::string::npos) return {};
  const std::string element = block.substr(origin, block.find("/>", origin) - origin);
  std::vector<double> out = attributeNumbers(element, "xyz");
  const std::vector<double> rpy = attributeNumbers(element, "rpy");
  out.insert(out.end(), rpy.begin(), rpy.end());
  return out;
}

// The table in dvrk_instrument.cpp is the URDF's, read here from the files shipped beside the
// meshes: a mesh moved in the table, or a file updated, fails.
TEST(DvrkInstrument, EveryVisualOriginIsTheUrdfs) {
  const std::string urdf = readText(dvrkModelDir() / "model" / "psm.base.urdf.xacro") +
                           readText(dvrkModelDir() / "model" / "psm.tool.sca.urdf.xacro");
  ASSERT_FALSE(urdf.empty());
  for (const DvrkVisual& v : dvrkNeedleDriverVisuals()) {
    const std::vector<double> origin = urdfVisualOrigin(urdf, std::string(v.urdf_link));
    ASSERT_EQ(origin.size(), 6U) << v.urdf_link;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(origin[static_cast<std::size_t>(k)], v.xyz[k]) << v.urdf_link << " xyz " << k;
      EXPECT_EQ(origin[static_cast<std::size_t>(3 + k)], v.rpy[k]) << v.urdf_link << " rpy " << k;
    }
    EXPECT_TRUE(fs::is_regular_file(dvrkModelDir() / "meshes" / "psm" / std::string(v.mesh_file)))
        << v.mesh_file;
    EXPECT_NE(linkBlock(withoutComments(urdf), std::string(v.urdf_link))
                  .find("meshes/psm/" + std::string(v.mesh_file)),
              std::string::npos)
        << v.urdf_link << " does not draw " << v.mesh_file;
  }
}

TEST(DvrkInstrument, UrdfOriginsComposeRollPitchYawAboutFixedAxes) {
  const geometry::Pose T = urdfOrigin({0.1, 0.2, 0.3}, {0.0, 0.0, std::acos(-1.0) / 2});
  EXPECT_TRUE(T.linear().col(0).isApprox(Vec3::UnitY(), 1e-12));  // yaw: x turns to y
  EXPECT_EQ(T.translation(), Vec3(0.1, 0.2, 0.3));
  // Roll first, about the fixed x, then pitch about the fixed y: Ry(pi/2) Rx(pi/2) takes y to z
  // and then to x, and z to -y (pitch leaves it there).
  const geometry::Pose R = urdfOrigin({0, 0, 0}, {std::acos(-1.0) / 2, std::acos(-1.0) / 2, 0});
  EXPECT_TRUE((R.linear() * Vec3::UnitY()).isApprox(Vec3::UnitX(), 1e-12));
  EXPECT_TRUE((R.linear() * Vec3::UnitZ()).isApprox(-Vec3::UnitY(), 1e-12));
}

TEST(DvrkInstrument, AMissingMeshFolderNamesTheFile) {
  try {
    (void)dvrkInstrumentGeometry(kinematics::builtinTool("LND400006"), "/nonexistent/dvrk-model");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dvrk-model/meshes/psm/tool_main.dae"),
              std::string::npos)
        << e.what();
  }
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b);
  const double uni = cv::countNonZero(a | b);
  return uni > 0.0 ? inter / uni : 0.0;
}

// Drawn at the same joints, dVRK's needle driver lands where the console's model does (the same
// link frames), but is not the same shape: the model mismatch the realistic world gives.
TEST(DvrkInstrument, DrawsWhereTheConsolesModelIsButNotTheSameShape) {
  const render::GlContext context({.width = 16, .height = 16});
  const camera::StereoRig rig = camera::readOpenCvStereoCalibration(
      shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3);
  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  const PegTransferLayout layout = defaultPegTransferSetup().layout;
  SceneState scene = sceneStateForLayout(layout);
  ToolSceneState tool;
  tool.fk = psm.fk(std::vector<double>{0.1, -0.1, 0.12, 0.3, 0.4, -0.3}, 0.6);
  tool.T_cam_base = kinematics::cameraFromBasePlacingWrist(tool.fk, Vec3(0.005, 0.002, 0.09),
                                                           Vec3(0.4, -0.5, -0.75));
  scene.tools = {tool};
  const SceneMeshes meshes = sceneMeshesForLayout(layout);
  EndoscopeRenderer console_model(rig, {render::buildToolMeshes(psm.tool().geometry)}, meshes);
  EndoscopeRenderer dvrk(
      rig, {render::buildToolMeshes(dvrkInstrumentGeometry(psm.tool(), dvrkModelDir()))}, meshes);
  const SimFrame a = console_model.render(scene, EndoscopeOutputs::kSilhouettes);
  const SimFrame b = dvrk.render(scene, EndoscopeOutputs::kSilhouettes);
  ASSERT_GT(cv::countNonZero(a.tool_masks_left[0]), 1000);
  ASSERT_GT(cv::countNonZero(b.tool_masks_left[0]), 1000);
  const double overlap = iou(a.tool_masks_left[0], b.tool_masks_left[0]);
  std::printf("silhouette IoU, dVRK's meshes against the console's model: %.3f\n", overlap);
  EXPECT_GT(overlap, 0.6);
  EXPECT_LT(overlap, 0.97);
}

}  // namespace
}  // namespace sarpd::sim
