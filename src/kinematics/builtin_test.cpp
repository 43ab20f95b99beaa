#include <numbers>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>

namespace sarpd::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Builtin, ArmsHaveDesignLimits) {
  const ArmDefinition classic = builtinArm("PSM-Classic");
  EXPECT_EQ(classic.joints[0].q_max, 1.588);
  EXPECT_EQ(classic.joints[1].q_min, -0.925025);
  EXPECT_EQ(classic.joints[2].offset, -0.4318);
  EXPECT_EQ(classic.joints[2].q_max, 0.24);
  EXPECT_EQ(classic.joints[2].type, JointType::kPrismatic);
  const ArmDefinition si = builtinArm("PSM-Si");
  EXPECT_EQ(si.joints[0].q_min, -2.964);
  EXPECT_EQ(si.joints[1].q_min, -1.265);
  EXPECT_EQ(si.joints[1].q_max, 1.301);
  EXPECT_EQ(si.joints[2].offset, -0.4826);
  EXPECT_EQ(si.joints[2].q_max, 0.29);
  EXPECT_EQ(si.joints[0].alpha, kPi / 2);
  EXPECT_EQ(si.joints[1].offset, -kPi / 2);
}

TEST(Builtin, ToolsHaveDvrkValues) {
  const ToolDefinition lnd = builtinTool("LND400006");
  EXPECT_EQ(lnd.joints[0].d, 0.4162);
  EXPECT_EQ(lnd.joints[2].a, 0.0091);
  EXPECT_EQ(lnd.jaw_min, -0.698132);
  EXPECT_EQ(lnd.jaw_max, 1.39626);
  EXPECT_EQ(lnd.jaw_length, 0.0102);
  Mat3 R;
  R << 0, -1, 0, 0, 0, 1, -1, 0, 0;
  EXPECT_EQ(lnd.T_wristyaw_tip.linear(), R);
  EXPECT_EQ(lnd.T_wristyaw_tip.translation(), Vec3::Zero());
  const ToolDefinition si = builtinTool("LND420006");
  EXPECT_EQ(si.joints[0].d, 0.4670);
  EXPECT_EQ(si.jaw_min, -0.349066);
  const ToolDefinition pgf = builtinTool("PGF400093");
  EXPECT_EQ(pgf.joints[2].a, 0.0107);
  EXPECT_EQ(pgf.joints[0].q_max, 4.53786);
  const ToolDefinition mbf = builtinTool("MBF400172");
  EXPECT_EQ(mbf.joints[0].q_max, 4.4506);
  EXPECT_EQ(mbf.joints[1].q_max, 1.2217);
  EXPECT_EQ(mbf.joints[2].q_max, 1.5708);
}

TEST(Builtin, DvrkSpellingsAreAccepted) {
  EXPECT_EQ(builtinTool("LARGE_NEEDLE_DRIVER_400006").name, "LND400006");
  EXPECT_EQ(builtinTool("LARGE_NEEDLE_DRIVER:400006").name, "LND400006");
  EXPECT_EQ(builtinTool("LARGE_NEEDLE_DRIVER_420006").name, "LND420006");
  EXPECT_EQ(builtinTool("PROGRASP_FORCEPS:400093").name, "PGF400093");
  EXPECT_EQ(builtinTool("MARYLAND_BIPOLAR_FORCEPS_400172").name, "MBF400172");
  EXPECT_EQ(builtinToolShortName("LARGE_NEEDLE_DRIVER:400006"), "LND400006");
  EXPECT_EQ(builtinToolShortName("SCALPEL"), "");
  const std::vector<std::string> aliases = builtinToolAliases("LND400006");
  ASSERT_EQ(aliases.size(), 2u);
  EXPECT_EQ(aliases[0], "LARGE_NEEDLE_DRIVER_400006");
}

TEST(Builtin, UnknownNamesListTheValidOnes) {
  try {
    (void)builtinArm("ECM");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"ECM\""), std::string::npos) << m;
    EXPECT_NE(m.find("PSM-Classic"), std::string::npos) << m;
    EXPECT_NE(m.find("PSM-Si"), std::string::npos) << m;
  }
  try {
    (void)builtinTool("SCALPEL");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    for (const std::string& name : builtinToolNames()) {
      EXPECT_NE(m.find(name), std::string::npos) << m;
    }
  }
}

TEST(Builtin, DefaultPairing) {
  EXPECT_EQ(defaultToolFor("PSM-Classic"), "LND400006");
  EXPECT_EQ(defaultToolFor("PSM-Si"), "LND420006");
  // Every built-in arm fits every built-in tool.
  for (const std::string& arm : builtinArmNames()) {
    for (const std::string& tool : builtinToolNames()) {
      EXPECT_NO_THROW((void)Psm(builtinArm(arm), builtinTool(tool))) << arm << " + " << tool;
    }
  }
}

}  // namespace
}  // namespace sarpd::kinematics
