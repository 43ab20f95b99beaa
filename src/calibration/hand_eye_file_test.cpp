// The hand-eye YAML and dVRK's registration JSON.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sarpd/calibration/hand_eye_file.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::calibration {
namespace {

geometry::Pose samplePose() {
  geometry::Vec6 tau;
  tau << 0.09, -0.01, -0.05, 0.4, -2.0, 0.3;
  return geometry::se3Exp(tau);
}

TEST(HandEyeFile, RoundTripsExactly) {
  const auto path = sarpd::testing::testDirectory() / "handeye.yaml";
  HandEyeFile f;
  f.arm = "PSM2";
  f.T_cam_base = samplePose();
  f.square_m = 0.0030123;
  f.rms_px = 0.31;
  f.images_used = 18;
  writeHandEyeYaml(path, f);
  const HandEyeFile back = readHandEyeYaml(path);
  EXPECT_EQ(back.arm, "PSM2");
  EXPECT_EQ(back.T_cam_base.matrix(), f.T_cam_base.matrix());
  EXPECT_EQ(back.square_m, f.square_m);
  EXPECT_EQ(back.images_used, 18);
}

TEST(HandEyeFile, ErrorsNameTheField) {
  const auto dir = sarpd::testing::testDirectory();
  const auto e = [&](const std::string& text) {
    return sarpd::testing::errorOf(
        [&] { (void)readHandEyeYaml(sarpd::testing::writeText(dir / "h.yaml", text)); });
  };
  EXPECT_NE(e("T_cam_base: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n").find("arm"),
            std::string::npos);
  EXPECT_NE(e("arm: PSM1\n").find("T_cam_base"), std::string::npos);
  EXPECT_NE(e("arm: PSM1\nT_cam_base: [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n")
                .find("not a rotation"),
            std::string::npos);
  EXPECT_NE(e("arm: PSM1\nT_cam_base: [[1,0,0,0],[0,1,0,0],[0,0,1,0]]\n").find("4 rows"),
            std::string::npos);
  // A link's name that is not a name (the fuzzer's find: a matrix there).
  EXPECT_NE(e("arm: PSM1\nT_cam_base: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
              "board_link: [[1, 2]]\n")
                .find("board_link"),
            std::string::npos);
  EXPECT_NE(sarpd::testing::errorOf([&] {
              (void)readHandEyeYaml(dir / "none.yaml");
            }).find("cannot be opened"),
            std::string::npos);
}

TEST(HandEyeFile, DvrkJsonInBothAxes) {
  const auto dir = sarpd::testing::testDirectory();
  const geometry::Pose T = samplePose();
  writeDvrkRegistrationJson(dir / "cv.json", T, "camera", false);
  writeDvrkRegistrationJson(dir / "dvrk.json", T, "camera", true);
  const auto cv = nlohmann::json::parse(sarpd::testing::readText(dir / "cv.json"));
  const auto dvrk = nlohmann::json::parse(sarpd::testing::readText(dir / "dvrk.json"));
  EXPECT_EQ(cv["base-frame"]["reference-frame"], "camera");
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(cv["base-frame"]["transform"][r][c].get<double>(), T.matrix()(r, c));
      EXPECT_EQ(dvrk["base-frame"]["transform"][r][c].get<double>(),
                (r < 2 ? -1.0 : 1.0) * T.matrix()(r, c));
    }
}

TEST(HandEyeFile, ADvrkRegistrationReadsBackInEitherAxesAndEitherSpelling) {
  const auto dir = sarpd::testing::testDirectory();
  const geometry::Pose T = samplePose();
  writeDvrkRegistrationJson(dir / "PSM1-registration-open-cv.json", T, "camera", false);
  writeDvrkRegistrationJson(dir / "PSM1-registration-dVRK.json", T, "camera", true);
  const HandEyeFile cv = readDvrkRegistrationJson(dir / "PSM1-registration-open-cv.json", "PSM1");
  EXPECT_EQ(cv.arm, "PSM1");
  EXPECT_TRUE(cv.T_cam_base.isApprox(T, 1e-15));
  const HandEyeFile dvrk = readDvrkRegistrationJson(dir / "PSM1-registration-dVRK.json", "PSM1",
                                                    RegistrationAxes::kDvrk);
  EXPECT_TRUE(dvrk.T_cam_base.isApprox(T, 1e-15));
  // dVRK 2.4's system files spell the keys with underscores.
  const auto underscored = sarpd::testing::writeText(
      dir / "system.json",
      R"({"base_frame": {"reference_frame": "HRSV", "transform": [[-1.0, 0.0, 0.0, 0.18],
          [0.0, 0.866025404, 0.5, 0.4], [0.0, 0.5, -0.866025404, 0.475], [0, 0, 0, 1]]}})");
  const HandEyeFile u = readDvrkRegistrationJson(underscored, "PSM2");
  EXPECT_DOUBLE_EQ(u.T_cam_base.translation().z(), 0.475);
  // By extension: a .json is a registration, anything else sarpd's YAML.
  EXPECT_TRUE(readHandEyeFile(dir / "PSM1-registration-open-cv.json", "PSM1")
                  .T_cam_base.isApprox(T, 1e-15));
}

TEST(HandEyeFile, ABadRegistrationNamesTheFileAndTheField) {
  const auto dir = sarpd::testing::testDirectory();
  const auto e = [&](const std::string& text) {
    return sarpd::testing::errorOf([&] {
      (void)readDvrkRegistrationJson(sarpd::testing::writeText(dir / "r.json", text), "PSM1");
    });
  };
  const std::string file = (dir / "r.json").string();
  EXPECT_EQ(e(R"({"frame": {}})"), file + ": no 'base-frame' (or 'base_frame')");
  EXPECT_EQ(e(R"({"base-frame": {"reference-frame": "c"}})"),
            file + ": base-frame.transform: missing");
  EXPECT_NE(e(R"({"base-frame": {"reference-frame": "c", "transform": [[1, 0, 0, 0]]}})")
                .find(file + ": base-frame.transform"),
            std::string::npos);
  EXPECT_NE(e("{not json").find("not JSON"), std::string::npos);
  EXPECT_NE(sarpd::testing::errorOf([&] {
              (void)readDvrkRegistrationJson(dir / "none.json", "PSM1");
            }).find("cannot be opened"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::calibration
