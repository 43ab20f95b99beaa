#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/camera/camera_info_yaml.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/testing/files.hpp>

#include "test_cameras.hpp"

namespace sarpd::camera {
namespace {

using sarpd::testing::expectFileError;
using sarpd::testing::readText;
using sarpd::testing::replaced;
using sarpd::testing::testDirectory;
using sarpd::testing::writeText;

const std::filesystem::path kData = sarpd::shippedDataDir();
const std::filesystem::path kLeftFixture = kData / "camera" / "davinci_left.yaml";
const std::filesystem::path kRightFixture = kData / "camera" / "davinci_right.yaml";
const std::filesystem::path kDaVinciXml = kData / "davinci-tooltrack" / "out_camera_data.xml";

double maxAbsDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  return a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
}

void expectSameInfo(const CameraInfo& a, const CameraInfo& b) {
  EXPECT_EQ(a.image_width, b.image_width);
  EXPECT_EQ(a.image_height, b.image_height);
  EXPECT_EQ(a.camera_name, b.camera_name);
  EXPECT_EQ(a.distortion_model, b.distortion_model);
  EXPECT_LE(maxAbsDiff(a.camera_matrix, b.camera_matrix), 1e-12);
  EXPECT_LE(maxAbsDiff(a.distortion_coefficients, b.distortion_coefficients), 1e-12);
  EXPECT_LE(maxAbsDiff(a.rectification_matrix, b.rectification_matrix), 1e-12);
  EXPECT_LE(maxAbsDiff(a.projection_matrix, b.projection_matrix), 1e-12);
}

TEST(CameraInfoYaml, ReadsTheCameraCalibrationFixture) {
  const CameraInfo left = readCameraInfoYaml(kLeftFixture);
  EXPECT_EQ(left.image_width, 720);
  EXPECT_EQ(left.image_height, 576);
  EXPECT_EQ(left.camera_name, "davinci_endoscope/left");
  EXPECT_EQ(left.camera_matrix(0, 0), 854.73545);
  EXPECT_EQ(left.camera_matrix(0, 1), 0.0);
  EXPECT_EQ(left.camera_matrix(0, 2), 319.27086);
  EXPECT_EQ(left.camera_matrix(1, 1), 935.12673);
  EXPECT_EQ(left.camera_matrix(1, 2), 254.39946);
  EXPECT_EQ(left.camera_matrix(2, 2), 1.0);
  EXPECT_EQ(left.distortion_model, DistortionModel::kPlumbBob);
  ASSERT_EQ(left.distortion_coefficients.size(), 5);
  EXPECT_EQ(left.distortion_coefficients[0], -0.233388);
  EXPECT_EQ(left.distortion_coefficients[3], 0.001001);
  EXPECT_EQ(left.rectification_matrix(0, 1), 0.0257596);
  EXPECT_EQ(left.rectification_matrix(2, 0), -0.10004168);
  EXPECT_EQ(left.projection_matrix(0, 0), 959.86008);
  EXPECT_EQ(left.projection_matrix(1, 2), 268.54583);
  EXPECT_EQ(left.projection_matrix(0, 3), 0.0);

  const CameraInfo right = readCameraInfoYaml(kRightFixture);
  EXPECT_EQ(right.camera_name, "davinci_endoscope/right");
  EXPECT_EQ(right.camera_matrix(0, 0), 846.53089);
  EXPECT_EQ(right.distortion_coefficients[0], -0.341256);
  EXPECT_EQ(right.projection_matrix(0, 3), -5.25354);

  const CameraModel camera = cameraModelFromInfo(left);
  EXPECT_EQ(camera.K, (Intrinsics{854.73545, 935.12673, 319.27086, 254.39946}));
  EXPECT_EQ(camera.D, Distortion::plumbBob(-0.233388, 0.148033, -0.005827, 0.001001, 0.0));
}

TEST(CameraInfoYaml, FixturePairGivesTheDaVinciRig) {
  const StereoRig rig =
      stereoRigFromCameraInfos(readCameraInfoYaml(kLeftFixture), readCameraInfoYaml(kRightFixture));
  // Hand computation from the right P: baseline = 5.25354 / 959.86008 m.
  EXPECT_NEAR(rig.baseline(), 5.25354 / 959.86008, 1e-12);
  // The same rig as the OpenCV file, to the fixture's printed precision.
  const StereoRig xml = readOpenCvStereoCalibration(kDaVinciXml, 1e-3);
  EXPECT_LT(
      geometry::rotationAngle(rig.T_right_left.linear().transpose() * xml.T_right_left.linear()),
      1e-7);
  EXPECT_LT((rig.T_right_left.translation() - xml.T_right_left.translation()).norm(), 1e-8);
  EXPECT_NEAR(rig.left.K.fx, xml.left.K.fx, 5e-6);
  EXPECT_NEAR(rig.right.K.cy, xml.right.K.cy, 5e-6);
  EXPECT_NEAR(rig.right.D.k[1], xml.right.D.k[1], 5e-7);
}

TEST(CameraInfoYaml, WrittenFilesReadBackEqual) {
  const std::filesystem::path dir = testDirectory();
  StereoRig rig;
  rig.left = testing::daVinciLeft();
  rig.right = testing::daVinciRight();
  rig.T_right_left.linear() = geometry::so3Exp(Vec3(0.033, 0.024, -0.006));
  rig.T_right_left.translation() = Vec3(-5.456e-3, -0.093e-3, -0.418e-3);
  const auto [left, right] = cameraInfosFromStereoRig(rig, "davinci/left", "davinci/right");

  CameraInfo none = cameraInfoFromModel(testing::daVinciLeft(), "");
  none.distortion_model = DistortionModel::kNone;
  none.distortion_coefficients.resize(0);

  int n = 0;
  for (const CameraInfo& info :
       {left, right, cameraInfoFromModel(testing::hdRational(), "hd: \"quoted\" #1"), none}) {
    const std::filesystem::path path = dir / ("info" + std::to_string(n++) + ".yaml");
    writeCameraInfoYaml(path, info);
    expectSameInfo(readCameraInfoYaml(path), info);
  }
  const StereoRig back = stereoRigFromCameraInfos(readCameraInfoYaml(dir / "info0.yaml"),
                                                  readCameraInfoYaml(dir / "info1.yaml"));
  EXPECT_LT((back.T_right_left.matrix() - rig.T_right_left.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CameraInfoYaml, WrittenFileHasTheCameraCalibrationLayout) {
  const std::filesystem::path path = testDirectory() / "left.yaml";
  writeCameraInfoYaml(path, cameraInfoFromModel(testing::daVinciLeft(), "left"));
  const std::string text = readText(path);
  std::size_t at = 0;
  for (const char* key :
       {"image_width: 720\n", "image_height: 576\n", "camera_name: left\n",
        "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [", "distortion_model: plumb_bob\n",
        "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [",
        "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [",
        "projection_matrix:\n  rows: 3\n  cols: 4\n  data: ["}) {
    const std::size_t found = text.find(key, at);
    EXPECT_NE(found, std::string::npos) << "missing or out of order: " << key << "\n" << text;
    if (found != std::string::npos) at = found;
  }
}

TEST(CameraInfoYaml, OlderFilesWithoutDistortionModelAreReadAsPlumbBob) {
  const std::filesystem::path path = testDirectory() / "old.yaml";
  writeText(path, replaced(readText(kLeftFixture), "distortion_model: plumb_bob\n", ""));
  EXPECT_EQ(readCameraInfoYaml(path).distortion_model, DistortionModel::kPlumbBob);
}

// One bad edit of the left fixture, and what the reader must say about it.
struct BadYaml {
  const char* name;
  const char* from;
  const char* to;
  const char* field;
  const char* problem;
};

TEST(CameraInfoYaml, BadFilesNameTheFileAndField) {
  const std::filesystem::path dir = testDirectory();
  const std::string good = readText(kLeftFixture);
  const BadYaml cases[] = {
      {"malformed", "  rows: 1\n", "  rows: [1\n", "", "malformed YAML"},
      {"not_a_mapping", "image_width: 720\n", "- 720\n", "", "expected a YAML mapping"},
      {"missing_width", "image_width: 720\n", "", "image_width", "missing"},
      {"missing_camera_matrix", "camera_matrix:", "camera_matrices:", "camera_matrix", "missing"},
      {"missing_projection", "projection_matrix:", "projection:", "projection_matrix", "missing"},
      {"missing_data",
       "  data: [854.73545,   0.     , 319.27086,\n           0.     , 935.12673, "
       "254.39946,\n           0.     ,   0.     ,   1.     ]\n",
       "", "camera_matrix.data", "missing"},
      {"missing_rows", "camera_matrix:\n  rows: 3\n", "camera_matrix:\n", "camera_matrix.rows",
       "missing"},
      {"wrong_rows", "camera_matrix:\n  rows: 3", "camera_matrix:\n  rows: 4", "camera_matrix.rows",
       "expected 3, got 4"},
      {"wrong_cols", "  cols: 4", "  cols: 3", "projection_matrix.cols", "expected 4, got 3"},
      {"eight_numbers", "[854.73545,   0.     , 319.27086,", "[854.73545, 319.27086,",
       "camera_matrix.data", "expected 9 numbers, got 8 (rows: 3, cols: 3)"},
      {"short_distortion", "0.001001, 0.000000]", "0.001001]", "distortion_coefficients.data",
       "expected 5 numbers, got 4 (rows: 1, cols: 5)"},
      {"data_not_a_list", "[-0.233388, 0.148033, -0.005827, 0.001001, 0.000000]", "0.5",
       "distortion_coefficients.data", "expected a list of numbers"},
      {"non_numeric", "[854.73545,", "[eight,", "camera_matrix.data[0]",
       "expected a number, got 'eight'"},
      {"non_numeric_width", "image_width: 720", "image_width: wide", "image_width",
       "expected an integer, got 'wide'"},
      {"negative_height", "image_height: 576", "image_height: -576", "image_height",
       "must be positive"},
      {"nan", "935.12673", ".nan", "camera_matrix.data[4]", "expected a finite number"},
      {"inf", "-0.02410641", "-.inf", "rectification_matrix.data[3]", "expected a finite number"},
      {"not_a_rotation", "0.99469118", "0.8", "rectification_matrix.data", "not a rotation matrix"},
      {"skew", "[854.73545,   0.     ,", "[854.73545,   1.5    ,", "camera_matrix.data",
       "non-zero skew"},
      {"bottom_row", "0.     ,   0.     ,   1.     ]\ndistortion",
       "0.     ,   0.     ,   2.     ]\ndistortion", "camera_matrix.data",
       "expected a camera matrix"},
      {"unknown_model", "plumb_bob", "equidistant", "distortion_model",
       "unsupported model 'equidistant'"},
      {"count_for_model", "plumb_bob", "rational_polynomial", "distortion_coefficients.data",
       "rational_polynomial takes 8 coefficients"},
  };
  for (const BadYaml& c : cases) {
    SCOPED_TRACE(c.name);
    const std::filesystem::path path =
        writeText(dir / (std::string(c.name) + ".yaml"), replaced(good, c.from, c.to));
    expectFileError([&] { (void)readCameraInfoYaml(path); }, path, c.field, c.problem);
  }
}

TEST(CameraInfoYaml, MissingOrUnwritableFilesNameTheFile) {
  const std::filesystem::path dir = testDirectory();
  const std::filesystem::path missing = dir / "no_such_left.yaml";
  expectFileError([&] { (void)readCameraInfoYaml(missing); }, missing, "", "cannot open file");
  const std::filesystem::path scalar = writeText(dir / "scalar.yaml", "42\n");
  expectFileError([&] { (void)readCameraInfoYaml(scalar); }, scalar, "", "expected a YAML mapping");
  const std::filesystem::path unwritable = dir / "no_such_dir" / "left.yaml";
  expectFileError(
      [&] { writeCameraInfoYaml(unwritable, cameraInfoFromModel(testing::daVinciLeft(), "l")); },
      unwritable, "", "cannot open file for writing");
}

}  // namespace
}  // namespace sarpd::camera
