#include <string>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/world_options.hpp>

namespace sarpd::sim {
namespace {

TEST(WorldOptions, NamesRoundTripAndAnUnknownOneNamesTheOption) {
  for (const WorldKind k : {WorldKind::kNominal, WorldKind::kRealistic})
    EXPECT_EQ(worldKindFromName(toString(k), "--world"), k);
  try {
    (void)worldKindFromName("mars", "--world");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--world"), std::string::npos) << m;
    EXPECT_NE(m.find("mars"), std::string::npos) << m;
    EXPECT_NE(m.find("realistic"), std::string::npos) << m;
  }
}

TEST(WorldOptions, ValidateNamesTheNestedField) {
  WorldOptions o;
  o.lens.baseline_max_m = 1.0;
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("LensErrorOptions.baseline_max_m"), std::string::npos)
        << e.what();
  }
  o = {};
  o.dynamics_spread = 1.5;
  EXPECT_THROW(o.validate(), Error);
  EXPECT_NO_THROW(WorldOptions{}.validate());
}

TEST(WorldOptions, EachArmAndSeedHasItsOwnPlants) {
  WorldOptions o;
  const ArmDynamicsOptions a = armDynamics(o, 1, 0);
  const ArmDynamicsOptions b = armDynamics(o, 1, 1);
  const ArmDynamicsOptions c = armDynamics(o, 2, 0);
  for (std::size_t k = 0; k < 6; ++k) {
    const double nominal = o.dynamics.joints[k].inertia;
    EXPECT_GE(a.joints[k].inertia, (1.0 - o.dynamics_spread) * nominal);
    EXPECT_LE(a.joints[k].inertia, (1.0 + o.dynamics_spread) * nominal);
    EXPECT_DOUBLE_EQ(a.joints[k].pid.kp, o.dynamics.joints[k].pid.kp) << "dVRK's gains stay";
  }
  EXPECT_NE(a.joints[0].inertia, b.joints[0].inertia);
  EXPECT_NE(a.joints[0].inertia, c.joints[0].inertia);
  EXPECT_DOUBLE_EQ(a.joints[0].inertia, armDynamics(o, 1, 0).joints[0].inertia);
  o.dynamics_spread = 0.0;
  EXPECT_DOUBLE_EQ(armDynamics(o, 9, 1).joints[2].inertia, o.dynamics.joints[2].inertia);
}

}  // namespace
}  // namespace sarpd::sim
