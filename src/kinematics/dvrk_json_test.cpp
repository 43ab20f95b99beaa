#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/dvrk_json.hpp>
#include <sarpd/testing/files.hpp>

#include "test_util.hpp"

namespace sarpd::kinematics {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

fs::path fixture(const std::string& relative) {
  return sarpd::shippedDataDir() / "dvrk" / relative;
}

// Limits may differ by the rounding of degree values in the older format.
void expectSameJoints(const std::array<DhJoint, 3>& got, const std::array<DhJoint, 3>& want,
                      double limit_tol) {
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("joint " + std::to_string(i));
    EXPECT_EQ(got[i].name, want[i].name);
    EXPECT_EQ(got[i].type, want[i].type);
    EXPECT_EQ(got[i].alpha, want[i].alpha);  // exactly: 1.5708 is snapped to pi/2
    EXPECT_EQ(got[i].a, want[i].a);
    EXPECT_EQ(got[i].theta, want[i].theta);
    EXPECT_EQ(got[i].d, want[i].d);
    EXPECT_EQ(got[i].offset, want[i].offset);
    EXPECT_NEAR(got[i].q_min, want[i].q_min, limit_tol);
    EXPECT_NEAR(got[i].q_max, want[i].q_max, limit_tol);
  }
}

void expectSameTool(const ToolDefinition& got, const ToolDefinition& want, double limit_tol) {
  expectSameJoints(got.joints, want.joints, limit_tol);
  EXPECT_TRUE(test::posesNear(got.T_wristyaw_tip, want.T_wristyaw_tip, 1e-15));
  EXPECT_NEAR(got.jaw_min, want.jaw_min, limit_tol);
  EXPECT_NEAR(got.jaw_max, want.jaw_max, limit_tol);
  EXPECT_EQ(got.jaw_length, want.jaw_length);
  EXPECT_EQ(got.geometry.keypoints.size(), want.geometry.keypoints.size());
}

TEST(DvrkJson, ArmFixturesGiveTheBuiltinArms) {
  const ArmDefinition classic = readDvrkArmJson(fixture("kinematic/psm-classic.json"));
  EXPECT_EQ(classic.name, "psm-classic");
  EXPECT_NE(classic.source.find("psm-classic.json"), std::string::npos);
  EXPECT_EQ(classic.joints, builtinArm("PSM-Classic").joints);
  EXPECT_EQ(readDvrkArmJson(fixture("kinematic/psm-si.json")).joints, builtinArm("PSM-Si").joints);
}

TEST(DvrkJson, ToolFixturesGiveTheBuiltinTools) {
  for (const std::string name : {"LARGE_NEEDLE_DRIVER_400006", "LARGE_NEEDLE_DRIVER_420006",
                                 "PROGRASP_FORCEPS_400093", "MARYLAND_BIPOLAR_FORCEPS_400172"}) {
    SCOPED_TRACE(name);
    const ToolDefinition tool = readDvrkToolJson(fixture("tool/" + name + ".json"));
    EXPECT_EQ(tool.name, name);
    const ToolDefinition builtin = builtinTool(name);
    EXPECT_EQ(tool.joints, builtin.joints);
    expectSameTool(tool, builtin, 0.0);
  }
}

TEST(DvrkJson, ChainsFromFilesMoveLikeTheBuiltins) {
  const Psm from_files(readDvrkArmJson(fixture("kinematic/psm-si.json")),
                       readDvrkToolJson(fixture("tool/LARGE_NEEDLE_DRIVER_420006.json")));
  const Psm builtin(builtinArm("PSM-Si"), builtinTool("LND420006"));
  std::mt19937 rng(4);
  for (int i = 0; i < 100; ++i) {
    const PsmJoints q = test::randomJoints(rng, builtin);
    EXPECT_TRUE(test::posesNear(from_files.tipPose(q), builtin.tipPose(q), 0.0));  // same numbers
  }
}

TEST(DvrkJson, OlderOneFilePerArmFormat) {
  const DvrkPsmDefinition psm = readDvrkPsmJson(fixture("arm/psm-large-needle-driver.json"));
  // Degrees of "tool-joint-limit" vs radians of the built-ins: 260 degrees = 4.5378561 rad vs
  // dVRK's 4.53786, so compare limits to 1e-5.
  expectSameJoints(psm.arm.joints, builtinArm("PSM-Classic").joints, 1e-5);
  ToolDefinition want = builtinTool("LND400006");
  expectSameJoints(psm.tool.joints, want.joints, 1e-5);
  EXPECT_TRUE(test::posesNear(psm.tool.T_wristyaw_tip, want.T_wristyaw_tip, 1e-15));
  EXPECT_NEAR(psm.tool.jaw_min, -40.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(psm.tool.jaw_max, 80.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(psm.arm.joints[2].q_max, 0.24, 1e-15);  // mm in the file
  EXPECT_NO_THROW((void)Psm(psm.arm, psm.tool));
}

TEST(DvrkJson, OlderFormatWithTheJawAsSeventhLink) {
  const DvrkPsmDefinition psm =
      readDvrkPsmJson(fixture("arm/psm-large-needle-driver-7-links.json"));
  expectSameJoints(psm.arm.joints, builtinArm("PSM-Classic").joints, 0.0);
  expectSameJoints(psm.tool.joints, builtinTool("LND400006").joints, 0.0);
  EXPECT_EQ(psm.tool.jaw_min, -0.698132);
  EXPECT_EQ(psm.tool.jaw_max, 1.39626);
}

TEST(DvrkJson, SnapsNearMultiplesOfQuarterPi) {
  EXPECT_EQ(snapToQuarterPi(1.5708), kPi / 2);
  EXPECT_EQ(snapToQuarterPi(-1.5708), -kPi / 2);
  EXPECT_EQ(snapToQuarterPi(0.7854), kPi / 4);
  EXPECT_EQ(snapToQuarterPi(3.1416), kPi);
  EXPECT_EQ(snapToQuarterPi(0.00005), 0.0);
  EXPECT_EQ(snapToQuarterPi(1.5), 1.5);
  EXPECT_EQ(snapToQuarterPi(1.5710), 1.5710);  // 2.04e-4 away: kept
}

// ---- bad input: every problem names the file and the field --------------------------------

class DvrkJsonBadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sarpd::testing::testDirectory(); }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    return sarpd::testing::writeText(dir_ / name, text);
  }

  static std::string jointText(const std::string& type, const std::string& extra = "") {
    return R"({"name": "j", "alpha": 0.0, "A": 0.0, "theta": 0.0, "D": 0.0, "type": ")" + type +
           R"(", "offset": 0.0, "qmin": -1.0, "qmax": 1.0)" + extra + "}";
  }

  // An arm file whose third joint is `third`.
  std::string armText(const std::string& third) const {
    return R"({"DH": {"convention": "modified", "joints": [)" + jointText("revolute") + ", " +
           jointText("revolute") + ", " + third + "]}}";
  }

  static std::string toolText(const std::string& tooltip, const std::string& jaw) {
    std::string t = R"({"DH": {"convention": "modified", "joints": [)" + jointText("revolute") +
                    ", " + jointText("revolute") + ", " + jointText("revolute") + "]}";
    if (!jaw.empty()) t += R"(, "jaw": )" + jaw;
    if (!tooltip.empty()) t += R"(, "tooltip-offset": )" + tooltip;
    return t + "}";
  }

  // Expects sarpd::Error whose message starts with the file and names the field.
  template <typename F>
  void expectError(F&& read, const fs::path& file, const std::string& field,
                   const std::string& problem) {
    try {
      read(file);
      ADD_FAILURE() << "expected sarpd::Error for " << field;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;
      if (!field.empty()) {
        EXPECT_NE(m.find(": " + field + ": "), std::string::npos) << m;
      }
      EXPECT_NE(m.find(problem), std::string::npos) << m;
    }
  }

  static void readArm(const fs::path& f) { (void)readDvrkArmJson(f); }
  static void readTool(const fs::path& f) { (void)readDvrkToolJson(f); }
  static void readPsm(const fs::path& f) { (void)readDvrkPsmJson(f); }

  fs::path dir_;
};

TEST_F(DvrkJsonBadInput, UnknownJointTypeMessageIsExact) {
  const fs::path f = write("PSM.json", armText(jointText("slider")));
  try {
    (void)readDvrkArmJson(f);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              f.string() +
                  ": DH.joints[2].type: expected \"revolute\" or \"prismatic\", got "
                  "\"slider\"");
  }
}

TEST_F(DvrkJsonBadInput, MissingFile) {
  expectError(readArm, dir_ / "absent.json", "", "cannot open file");
  expectError(readTool, dir_ / "absent.json", "", "cannot open file");
}

TEST_F(DvrkJsonBadInput, MalformedJson) {
  expectError(readArm, write("a.json", R"({"DH": {"joints": [}})"), "", "malformed JSON");
  // NaN is not JSON; a number too large for a double is refused too.
  expectError(readArm, write("b.json", armText(jointText("prismatic", R"(, "mass": NaN)"))), "",
              "malformed JSON");
  expectError(readArm, write("c.json", armText(jointText("prismatic", R"(, "mass": 1e999)"))), "",
              "malformed JSON");
  expectError(readArm, write("d.json", "[1, 2]"), "", "expected a JSON object");
}

TEST_F(DvrkJsonBadInput, MissingFields) {
  expectError(readArm, write("a.json", "{}"), "DH", "missing");
  expectError(readArm, write("b.json", R"({"DH": {"convention": "modified"}})"), "DH.joints",
              "missing");
  std::string no_alpha = jointText("prismatic");
  no_alpha.replace(no_alpha.find(R"("alpha": 0.0, )"), 14, "");
  expectError(readArm, write("c.json", armText(no_alpha)), "DH.joints[2].alpha", "missing");
  expectError(readArm,
              write("d.json", armText(R"({"alpha": 0, "A": 0, "theta": 0, "D": 0, "offset": 0})")),
              "DH.joints[2].type", "missing");
  expectError(readTool, write("e.json", toolText("", "")), "jaw", "missing");
  expectError(readTool, write("f.json", toolText("", R"({"qmin": 0.1})")), "jaw.qmax", "missing");
  expectError(readArm,
              write("g.json",
                    armText(jointText("prismatic")
                                .replace(jointText("prismatic").find(R"(, "qmax": 1.0)"), 13, ""))),
              "DH.joints[2].qmax", "missing");
}

TEST_F(DvrkJsonBadInput, WrongTypesAndValues) {
  expectError(readArm, write("a.json", armText(R"({"alpha": 0, "A": "zero", "theta": 0, "D": 0,
                                          "type": "prismatic", "offset": 0})")),
              "DH.joints[2].A", "expected a number, got \"zero\"");
  expectError(readArm, write("b.json", armText(R"({"alpha": "nan", "A": 0, "theta": 0, "D": 0,
                                          "type": "prismatic", "offset": 0})")),
              "DH.joints[2].alpha", "expected a number");
  expectError(readArm, write("c.json", armText(jointText("prismatic", R"(, "qmin": 2.0)"))),
              "DH.joints[2].qmax", "below qmin");
  expectError(readArm, write("d.json", R"({"DH": {"convention": "standard", "joints": []}})"),
              "DH.convention", "expected \"modified\"");
  expectError(readArm, write("e.json", R"({"DH": {"convention": "modified", "joints": 3}})"),
              "DH.joints", "expected an array");
  // The same file with the values fixed reads (so the cases above fail for their reason).
  EXPECT_NO_THROW((void)readDvrkArmJson(write("f.json", armText(jointText("prismatic")))));
}

TEST_F(DvrkJsonBadInput, WrongJointCounts) {
  const std::string two = R"({"DH": {"convention": "modified", "joints": [)" +
                          jointText("revolute") + ", " + jointText("revolute") + "]}}";
  expectError(readArm, write("a.json", two), "DH.joints", "expected 3 joints");
  expectError(readTool, write("b.json", two), "DH.joints", "expected 3 joints");
  expectError(readPsm, write("c.json", two), "DH.joints", "expected 6 or 7 joints");
}

TEST_F(DvrkJsonBadInput, WrongMatrices) {
  const std::string jaw = R"({"qmin": -0.3, "qmax": 1.0})";
  expectError(readTool,
              write("a.json", toolText("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]", jaw)),
              "tooltip-offset", "expected a 4x4 matrix (4 rows of 4 numbers), got 3 rows");
  expectError(
      readTool,
      write("b.json", toolText("[[1, 0, 0, 0], [0, 1, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", jaw)),
      "tooltip-offset", "3 numbers in row 1");
  expectError(
      readTool,
      write("c.json", toolText("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]", jaw)),
      "tooltip-offset", "last row");
  expectError(
      readTool,
      write("d.json", toolText("[[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", jaw)),
      "tooltip-offset", "not a rotation");
  expectError(readTool,
              write("e.json",
                    toolText("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, \"x\"], [0, 0, 0, 1]]", jaw)),
              "tooltip-offset[2][3]", "expected a number");
  // 4-digit rotations as in dVRK's 5 mm tools are accepted and made orthonormal.
  const fs::path ok =
      write("LARGE_TOOL.json", toolText("[[0.7071, 0.7071, 0, 0], [0, 0, -1, -0.02], "
                                        "[-0.7071, 0.7071, 0, 0], [0, 0, 0, 1]]",
                                        jaw));
  const ToolDefinition t = readDvrkToolJson(ok);
  EXPECT_LT(
      (t.T_wristyaw_tip.linear().transpose() * t.T_wristyaw_tip.linear() - Mat3::Identity()).norm(),
      1e-14);
  EXPECT_EQ(t.T_wristyaw_tip.translation(), Vec3(0, -0.02, 0));
  // A tool that is not built in gets the parametric look with its own a6.
  EXPECT_NE(t.geometry.part("clevis"), nullptr);
}

TEST_F(DvrkJsonBadInput, OlderFormatProblems) {
  const std::string link = R"({"alpha": 0, "A": 0, "theta": 0, "D": 0, "type": "revolute",
                               "offset": 0})";
  std::string links;
  for (int i = 0; i < 6; ++i)
    links += (i ? ", " : "") + link;
  expectError(readPsm, write("a.json", R"({"DH": {"links": [)" + links + "]}}"),
              "DH.links[0].convention", "missing");
  std::string with_convention = link;
  with_convention.insert(1, R"("convention": "modified", )");
  std::string good;
  for (int i = 0; i < 6; ++i)
    good += (i ? ", " : "") + with_convention;
  expectError(readPsm,
              write("b.json", R"({"DH": {"links": [)" + good +
                                  R"(]}, "tool-joint-limit": {"lower": [1, 2], "upper": []}})"),
              "tool-joint-limit.lower", "expected 7 numbers");
  std::string standard = with_convention;
  standard.replace(standard.find("modified"), 8, "standard");
  expectError(readPsm, write("c.json", R"({"DH": {"links": [)" + good + ", " + standard + "]}}"),
              "DH.links[6].convention", "expected \"modified\"");
}

}  // namespace
}  // namespace sarpd::kinematics
