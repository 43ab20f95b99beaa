#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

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

const std::filesystem::path kDaVinciXml =
    sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml";
constexpr double kMillimetre = 1e-3;

void expectSameRig(const StereoRig& a, const StereoRig& b) {
  EXPECT_EQ(a.left.width, b.left.width);
  EXPECT_EQ(a.left.height, b.left.height);
  EXPECT_EQ(a.right.width, b.right.width);
  EXPECT_EQ(a.left.D.model, b.left.D.model);
  EXPECT_EQ(a.right.D.model, b.right.D.model);
  for (const auto& [x, y] : {std::pair{a.left, b.left}, std::pair{a.right, b.right}}) {
    EXPECT_NEAR(x.K.fx, y.K.fx, 1e-12 * y.K.fx);
    EXPECT_NEAR(x.K.fy, y.K.fy, 1e-12 * y.K.fy);
    EXPECT_NEAR(x.K.cx, y.K.cx, 1e-12 * y.K.fx);
    EXPECT_NEAR(x.K.cy, y.K.cy, 1e-12 * y.K.fy);
    for (std::size_t i = 0; i < 8; ++i)
      EXPECT_NEAR(x.D.k[i], y.D.k[i], 1e-12) << i;
  }
  EXPECT_LT((a.T_right_left.matrix() - b.T_right_left.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(OpenCvStereoFile, ReadsTheDaVinciCalibration) {
  const StereoRig rig = readOpenCvStereoCalibration(kDaVinciXml, kMillimetre);
  EXPECT_EQ(rig.left.width, 720);
  EXPECT_EQ(rig.left.height, 576);
  EXPECT_EQ(rig.right.width, 720);
  EXPECT_EQ(rig.left.K.fx, 8.5473544723081682e+02);
  EXPECT_EQ(rig.left.K.fy, 9.3512673390478210e+02);
  EXPECT_EQ(rig.left.K.cx, 3.1927085947812736e+02);
  EXPECT_EQ(rig.right.K.cx, 3.6945325184767540e+02);
  EXPECT_EQ(rig.left.D.model, DistortionModel::kPlumbBob);
  EXPECT_EQ(rig.left.D.k[0], -2.3338846774464198e-01);
  EXPECT_EQ(rig.left.D.k[3], 1.0011214909768740e-03);
  EXPECT_EQ(rig.right.D.k[0], -3.4125631606089685e-01);
  EXPECT_EQ(rig.right.D.k[4], 0.0);
  EXPECT_NEAR(rig.T_right_left.linear()(0, 1), 6.2004859772351187e-03, 1e-15);
  EXPECT_NEAR(rig.T_right_left.linear()(2, 2), 9.9916300195269392e-01, 1e-15);
  // T is in millimetres in the file.
  EXPECT_NEAR(rig.T_right_left.translation().x(), -5.4564459598763104e-03, 1e-18);
  EXPECT_NEAR(rig.T_right_left.translation().z(), -4.1810215922605509e-04, 1e-18);
  // Baseline by hand from T, and as OpenCV's rectification in the same file has it
  // (|P2[0][3] / P2[0][0]|, mm): 5.473 mm.
  const double by_hand = std::sqrt(5.4564459598763104 * 5.4564459598763104 +
                                   9.3399507633118009e-02 * 9.3399507633118009e-02 +
                                   4.1810215922605509e-01 * 4.1810215922605509e-01) *
                         1e-3;
  EXPECT_NEAR(rig.baseline(), by_hand, 1e-15);
  EXPECT_NEAR(rig.baseline(), 4.7201323534539906e+03 / 8.6240215746974980e+02 * 1e-3, 1e-10);
  EXPECT_NEAR(rig.baseline(), 5.473e-3, 1e-6);
}

TEST(OpenCvStereoFile, UnitScalesOnlyTheTranslation) {
  const StereoRig mm = readOpenCvStereoCalibration(kDaVinciXml, kMillimetre);
  const StereoRig as_metres = readOpenCvStereoCalibration(kDaVinciXml, 1.0);
  EXPECT_NEAR((as_metres.T_right_left.translation() - 1e3 * mm.T_right_left.translation()).norm(),
              0.0, 1e-12);
  EXPECT_EQ(as_metres.T_right_left.linear(), mm.T_right_left.linear());
  EXPECT_EQ(as_metres.left, mm.left);
}

TEST(OpenCvStereoFile, FourAndEightCoefficients) {
  const std::filesystem::path dir = testDirectory();
  const std::string xml = readText(kDaVinciXml);
  const std::string d1 =
      "<rows>5</rows>\n  <cols>1</cols>\n  <dt>d</dt>\n  <data>\n    -2.3338846774464198e-01 "
      "1.4803342749343920e-01\n    -5.8272881006412982e-03 1.0011214909768740e-03 0.</data></D1>";
  const std::filesystem::path four = writeText(
      dir / "four.xml",
      replaced(xml, d1,
               "<rows>1</rows>\n  <cols>4</cols>\n  <dt>d</dt>\n  <data>\n    -0.25 0.125 0.001 "
               "0.002</data></D1>"));
  const StereoRig rig4 = readOpenCvStereoCalibration(four, kMillimetre);
  EXPECT_EQ(rig4.left.D, Distortion::plumbBob(-0.25, 0.125, 0.001, 0.002, 0.0));

  const std::filesystem::path eight = writeText(
      dir / "eight.xml",
      replaced(xml, d1,
               "<rows>8</rows>\n  <cols>1</cols>\n  <dt>d</dt>\n  <data>\n    -0.25 0.125 0.001 "
               "0.002 0.01 0.02 0.03 0.04</data></D1>"));
  const StereoRig rig8 = readOpenCvStereoCalibration(eight, kMillimetre);
  EXPECT_EQ(rig8.left.D,
            Distortion::rationalPolynomial(-0.25, 0.125, 0.001, 0.002, 0.01, 0.02, 0.03, 0.04));
}

TEST(OpenCvStereoFile, WrittenFilesReadBackEqual) {
  const std::filesystem::path dir = testDirectory();
  StereoRig rational = readOpenCvStereoCalibration(kDaVinciXml, kMillimetre);
  rational.left.D =
      Distortion::rationalPolynomial(-0.25, 0.125, 0.001, 0.002, 0.01, 0.02, 0.03, 0.04);
  for (const StereoRig& rig : {readOpenCvStereoCalibration(kDaVinciXml, kMillimetre), rational}) {
    for (const char* name : {"rig.xml", "rig.yml", "rig.yaml"}) {
      SCOPED_TRACE(name);
      const std::filesystem::path path = dir / name;
      writeOpenCvStereoCalibration(path, rig, kMillimetre);
      expectSameRig(readOpenCvStereoCalibration(path, kMillimetre), rig);
      // The file holds T in the unit asked for.
      EXPECT_NEAR((readOpenCvStereoCalibration(path, 1.0).T_right_left.translation() -
                   1e3 * rig.T_right_left.translation())
                      .norm(),
                  0.0, 1e-12);
    }
  }
}

TEST(OpenCvStereoFile, WriterRejectsWhatItCannotWrite) {
  const std::filesystem::path dir = testDirectory();
  const StereoRig rig = readOpenCvStereoCalibration(kDaVinciXml, kMillimetre);
  const std::filesystem::path txt = dir / "rig.txt";
  expectFileError([&] { writeOpenCvStereoCalibration(txt, rig, kMillimetre); }, txt, "",
                  "unknown extension");
  EXPECT_THROW(writeOpenCvStereoCalibration(dir / "rig.xml", rig, 0.0), Error);
  StereoRig mixed = rig;
  mixed.right.height = 480;
  EXPECT_THROW(writeOpenCvStereoCalibration(dir / "rig.xml", mixed, kMillimetre), Error);
}

// Edits of the da Vinci file, and what the reader must say about the result.
struct BadXml {
  const char* name;
  std::vector<std::pair<const char*, const char*>> edits;
  const char* field;
  const char* problem;
};

TEST(OpenCvStereoFile, BadFilesNameTheFileAndField) {
  const std::filesystem::path dir = testDirectory();
  const std::string good = readText(kDaVinciXml);
  const std::vector<BadXml> cases = {
      {"malformed", {{"</M1>", "</M3>"}}, "", "malformed OpenCV FileStorage file: line 19: "},
      {"missing_m2", {{"<M2 type_id", "<M9 type_id"}, {"</M2>", "</M9>"}}, "M2", "missing"},
      {"missing_t", {{"<T type_id", "<U type_id"}, {"</T>", "</U>"}}, "T", "missing"},
      {"missing_width", {{"<image_Width>720</image_Width>", ""}}, "image_Width", "missing"},
      {"wrong_rows", {{"<rows>3</rows>", "<rows>2</rows>"}}, "M1.rows", "expected 3, got 2"},
      {"eight_numbers",
       {{"8.5473544723081682e+02 0. 3.1927085947812736e+02 0.",
         "8.5473544723081682e+02 3.1927085947812736e+02 0."}},
       "M1.data",
       "expected 9 numbers, got 8 (rows: 3, cols: 3)"},
      {"non_numeric", {{"8.5473544723081682e+02", "eight"}}, "M1.data[0]", "expected a number"},
      {"nan", {{"9.3959694097508543e+02", ".Nan"}}, "M2.data[4]", "expected a finite number"},
      {"inf", {{"-4.1810215922605509e-01", "-.Inf"}}, "T.data[2]", "expected a finite number"},
      {"not_a_rotation",
       {{"9.9969412242060196e-01", "8.9969412242060196e-01"}},
       "R.data",
       "not a rotation matrix"},
      {"skew",
       {{"8.5473544723081682e+02 0.", "8.5473544723081682e+02 2."}},
       "M1.data",
       "non-zero skew"},
      {"six_coefficients",
       {{"<rows>5</rows>", "<rows>6</rows>"},
        {"1.0011214909768740e-03 0.</data></D1>", "1.0011214909768740e-03 0. 0.</data></D1>"}},
       "D1.data",
       "expected 4, 5 or 8 distortion coefficients, got 6"},
      {"short_distortion",
       {{"1.0011214909768740e-03 0.</data></D1>", "1.0011214909768740e-03</data></D1>"}},
       "D1.data",
       "expected 5 numbers, got 4 (rows: 5, cols: 1)"},
      {"fractional_width",
       {{"<image_Width>720", "<image_Width>72.5"}},
       "image_Width",
       "expected an integer, got 72.5"},
      {"zero_baseline",
       {{"-5.4564459598763104e+00 -9.3399507633118009e-02\n    -4.1810215922605509e-01",
         "0. 0. 0."}},
       "T",
       "baseline is 0"},
  };
  for (const BadXml& c : cases) {
    SCOPED_TRACE(c.name);
    std::string text = good;
    for (const auto& [from, to] : c.edits)
      text = replaced(text, from, to);
    const std::filesystem::path path = writeText(dir / (std::string(c.name) + ".xml"), text);
    expectFileError([&] { (void)readOpenCvStereoCalibration(path, kMillimetre); }, path, c.field,
                    c.problem);
  }
}

TEST(OpenCvStereoFile, MissingMalformedYamlAndBadUnit) {
  const std::filesystem::path dir = testDirectory();
  const std::filesystem::path missing = dir / "no_such_calibration.xml";
  expectFileError([&] { (void)readOpenCvStereoCalibration(missing, kMillimetre); }, missing, "",
                  "cannot open file");

  const std::filesystem::path yml = dir / "rig.yml";
  writeOpenCvStereoCalibration(yml, readOpenCvStereoCalibration(kDaVinciXml, kMillimetre),
                               kMillimetre);
  const std::filesystem::path broken =
      writeText(dir / "broken.yml", replaced(readText(yml), "M2:", "M2: [: {"));
  expectFileError([&] { (void)readOpenCvStereoCalibration(broken, kMillimetre); }, broken, "",
                  "malformed OpenCV FileStorage file: line ");
  const std::filesystem::path empty = writeText(dir / "empty.xml", "");
  expectFileError([&] { (void)readOpenCvStereoCalibration(empty, kMillimetre); }, empty, "",
                  "empty file");
  const std::filesystem::path garbage = writeText(dir / "garbage.xml", "not a calibration <<<\n");
  expectFileError([&] { (void)readOpenCvStereoCalibration(garbage, kMillimetre); }, garbage, "",
                  "malformed OpenCV FileStorage file");
  const std::filesystem::path bad_rows =
      writeText(dir / "bad_rows.yml", replaced(readText(yml), "rows: 3", "rows: three"));
  expectFileError([&] { (void)readOpenCvStereoCalibration(bad_rows, kMillimetre); }, bad_rows,
                  "M1.rows", "expected an integer");

  EXPECT_THROW((void)readOpenCvStereoCalibration(kDaVinciXml, 0.0), Error);
  EXPECT_THROW((void)readOpenCvStereoCalibration(kDaVinciXml, std::nan("")), Error);
}

}  // namespace
}  // namespace sarpd::camera
