#include <gtest/gtest.h>

#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>

#include "test_util.hpp"

namespace sarpd::kinematics {
namespace {

TEST(ToolGeometry, PartsSitOnTheirLinks) {
  const ToolGeometry g = parametricToolGeometry(ParametricToolDims{0.0091, 0.0102});
  ASSERT_NE(g.part("shaft"), nullptr);
  EXPECT_EQ(g.part("shaft")->link, PsmLink::kRoll);
  const auto& shaft = std::get<ShaftShape>(g.part("shaft")->shape);
  EXPECT_DOUBLE_EQ(shaft.radius, 0.004);  // 8 mm instruments
  ASSERT_NE(g.part("clevis"), nullptr);
  EXPECT_EQ(g.part("clevis")->link, PsmLink::kWristPitch);
  EXPECT_GT(std::get<ClevisShape>(g.part("clevis")->shape).x_end, 0.0091);  // past the yaw pins
  ASSERT_NE(g.part("jaw_1"), nullptr);
  ASSERT_NE(g.part("jaw_2"), nullptr);
  EXPECT_EQ(g.part("jaw_1")->link, PsmLink::kJaw1);
  EXPECT_EQ(g.part("jaw_2")->link, PsmLink::kJaw2);
  EXPECT_EQ(std::get<JawShape>(g.part("jaw_1")->shape).side, 1.0);
  EXPECT_EQ(std::get<JawShape>(g.part("jaw_2")->shape).side, -1.0);
  EXPECT_DOUBLE_EQ(std::get<JawShape>(g.part("jaw_2")->shape).length, 0.0102);
  EXPECT_EQ(g.part("scalpel"), nullptr);
  EXPECT_FALSE(g.part("shaft")->mesh.has_value());
}

TEST(ToolGeometry, ToolTrackFramesMapOntoOurLinks) {
  // Hand mapping of tool_config.xml's frames (tool_geometry.hpp): J4/J5 (x, y, z) -> (-y, z, -x).
  // lnd_shaft_centre (8.814, 0, 0) mm lies 8.814 mm up the shaft: -z of the roll frame.
  auto k = keypointFromToolTrack("shaft_centre", Vec3(8.814, 0.0, 0.0));
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(k->link, PsmLink::kRoll);
  EXPECT_TRUE(test::vectorsNear(k->p_link, Vec3(0.0, 0.0, -0.008814), 1e-15));
  // The pivots lie on the pitch axis (the roll frame's y).
  k = keypointFromToolTrack("shaft_pivot_flat", Vec3(0.0, 0.0, -3.93));
  EXPECT_TRUE(test::vectorsNear(k->p_link, Vec3(0.0, -0.00393, 0.0), 1e-15));
  // lnd_logo_pivot_flat (0, -8.99, 2.65): on the yaw axis 8.99 mm from the pitch axis, i.e.
  // x = 8.99 mm (towards the yaw axis), y = 2.65 mm along the yaw axis.
  k = keypointFromToolTrack("logo_pivot_flat", Vec3(0.0, -8.99, 2.65));
  EXPECT_EQ(k->link, PsmLink::kWristPitch);
  EXPECT_TRUE(test::vectorsNear(k->p_link, Vec3(0.00899, 0.00265, 0.0), 1e-15));
  k = keypointFromToolTrack("tip_flat", Vec3(0.0, 0.635, 9.652));
  EXPECT_EQ(k->link, PsmLink::kJaw1);
  EXPECT_TRUE(test::vectorsNear(k->p_link, Vec3(0.0, 0.000635, 0.009652), 1e-15));
  EXPECT_EQ(keypointFromToolTrack("tip_deep", Vec3::Zero())->link, PsmLink::kJaw2);
  EXPECT_EQ(keypointFromToolTrack("tip", Vec3::Zero())->link, PsmLink::kTip);
  EXPECT_FALSE(keypointFromToolTrack("handle", Vec3::Zero()).has_value());
  EXPECT_EQ(toolTrackKeypointNames().size(), 16u);
}

TEST(ToolGeometry, KeypointsInBaseFollowTheirLinks) {
  const Psm psm(builtinArm("PSM-Classic"), builtinTool("LND400006"));
  const PsmJoints q = {0.2, -0.3, 0.15, 0.7, 0.4, -0.5};
  const PsmFk fk = psm.fk(q, 0.5);
  const ToolGeometry& g = psm.tool().geometry;
  const std::vector<BaseKeypoint> base = keypointsInBase(g, fk);
  ASSERT_EQ(base.size(), g.keypoints.size());
  ASSERT_EQ(base.size(), 18u);  // the two jaw tips and tool_config's 16
  for (std::size_t i = 0; i < base.size(); ++i) {
    EXPECT_EQ(base[i].name, g.keypoints[i].name);
    EXPECT_TRUE(test::vectorsNear(base[i].p_base,
                                  fk.link(g.keypoints[i].link) * g.keypoints[i].p_link, 1e-15));
  }
  // The parametric jaw tips are the FK jaw tips.
  EXPECT_EQ(base[0].name, "jaw_1_tip");
  EXPECT_TRUE(test::vectorsNear(base[0].p_base, fk.p_jaw_1_tip_base, 1e-15));
  EXPECT_EQ(base[1].name, "jaw_2_tip");
  EXPECT_TRUE(test::vectorsNear(base[1].p_base, fk.p_jaw_2_tip_base, 1e-15));
  // Shaft keypoints lie on the shaft or its pitch pins: the centre is on the shaft line through
  // the RCM, 8.814 mm before the pitch point.
  const Vec3 p_pitch = fk.link(PsmLink::kRoll).translation();
  for (const BaseKeypoint& k : base) {
    if (k.name == "shaft_centre") {
      EXPECT_NEAR((k.p_base - p_pitch).norm(), 0.008814, 1e-12);
      EXPECT_NEAR(k.p_base.normalized().dot(p_pitch.normalized()), 1.0, 1e-12);
    }
  }
  EXPECT_EQ(g.keypointsOn(PsmLink::kRoll).size(), 3u);
  EXPECT_EQ(g.keypointsOn(PsmLink::kWristPitch).size(), 10u);
  EXPECT_EQ(g.keypointsOn(PsmLink::kJaw1).size(), 2u);
}

}  // namespace
}  // namespace sarpd::kinematics
