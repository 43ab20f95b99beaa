#include <set>
#include <string>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/world_look.hpp>

namespace sarpd::sim {
namespace {

TEST(BlackBodyColour, TheWhiteBalancesOwnTemperatureIsNeutral) {
  const Eigen::Vector3f c = blackBodyColour(5500.0, 5500.0);
  EXPECT_NEAR(c.x(), 1.0F, 1e-5F);
  EXPECT_NEAR(c.y(), 1.0F, 1e-5F);
  EXPECT_NEAR(c.z(), 1.0F, 1e-5F);
}

TEST(BlackBodyColour, AWarmLightIsRedderAndACoolOneBluerWithUnitLuminance) {
  const Eigen::Vector3f warm = blackBodyColour(3000.0, 5500.0);
  const Eigen::Vector3f cool = blackBodyColour(6500.0, 5500.0);
  EXPECT_GT(warm.x(), warm.y());
  EXPECT_GT(warm.y(), warm.z());
  EXPECT_LT(cool.x(), cool.y());
  EXPECT_GT(cool.z(), cool.y());
  for (const Eigen::Vector3f& c : {warm, cool})
    EXPECT_NEAR(0.2126F * c.x() + 0.7152F * c.y() + 0.0722F * c.z(), 1.0F, 1e-5F);
  // A halogen lamp under a daylight white balance is strongly orange: blue well under half red.
  EXPECT_LT(warm.z(), 0.6F * warm.x());
  // Monotonic in temperature: blue over red grows with it.
  double last = 0.0;
  for (double k = 2000.0; k <= 10000.0; k += 500.0) {
    const Eigen::Vector3f c = blackBodyColour(k, 5500.0);
    EXPECT_GT(c.z() / c.x(), last) << k;
    last = c.z() / c.x();
  }
  EXPECT_THROW((void)blackBodyColour(500.0, 5500.0), Error);
  EXPECT_THROW((void)blackBodyColour(5000.0, 0.0), Error);
}

TEST(WorldLook, DrawsAreWithinTheirRangesDeterministicAndDifferBySeed) {
  const LookOptions o;
  std::set<Background> backgrounds;
  std::set<double> temperatures;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const WorldLook a = drawWorldLook(o, seed);
    const WorldLook b = drawWorldLook(o, seed);
    EXPECT_EQ(a.light_temperature_k, b.light_temperature_k);
    EXPECT_EQ(a.background, b.background);
    EXPECT_GE(a.light_temperature_k, 3000.0);
    EXPECT_LE(a.light_temperature_k, 6500.0);
    EXPECT_GE(a.light_intensity, 0.7);
    EXPECT_LE(a.light_intensity, 1.4);
    EXPECT_GE(a.haze_density, 0.0);
    EXPECT_LE(a.haze_density, 0.2);
    EXPECT_GE(a.jpeg_quality, 70);
    EXPECT_LE(a.jpeg_quality, 95);
    EXPECT_GE(a.bench_grey, 0.55);
    EXPECT_LE(a.bench_grey, 0.92);
    EXPECT_TRUE(a.auto_exposure);
    EXPECT_GE(a.exposure_s, 0.008);
    EXPECT_LE(a.exposure_s, 0.020);
    EXPECT_EQ(a.exposure_instants, 3);
    backgrounds.insert(a.background);
    temperatures.insert(a.light_temperature_k);
  }
  EXPECT_EQ(backgrounds.size(), 2U);
  EXPECT_EQ(temperatures.size(), 40U);
}

TEST(WorldLook, EachEffectHasItsSwitchAndTheBackgroundCanBeFixed) {
  LookOptions o;
  o.haze = false;
  o.jpeg = false;
  o.auto_exposure = false;
  o.motion_blur = false;
  o.background = BackgroundChoice::kBench;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const WorldLook l = drawWorldLook(o, seed);
    EXPECT_EQ(l.haze_density, 0.0);
    EXPECT_EQ(l.jpeg_quality, 0);
    EXPECT_FALSE(l.auto_exposure);
    EXPECT_EQ(l.exposure_s, 0.0);
    EXPECT_EQ(l.exposure_instants, 1);
    EXPECT_EQ(l.background, Background::kBench);
  }
  // Switching an effect off leaves the other draws as they were.
  const WorldLook on = drawWorldLook(LookOptions{}, 3);
  const WorldLook off = drawWorldLook(o, 3);
  EXPECT_EQ(on.light_temperature_k, off.light_temperature_k);
  EXPECT_EQ(on.noise_sigma, off.noise_sigma);
  EXPECT_EQ(on.jpeg_quality, drawWorldLook(LookOptions{.motion_blur = false}, 3).jpeg_quality);
}

TEST(WorldLook, NamesRoundTripAndBadOptionsNameTheirField) {
  for (const BackgroundChoice c :
       {BackgroundChoice::kPerSeed, BackgroundChoice::kTissue, BackgroundChoice::kBench})
    EXPECT_EQ(backgroundChoiceFromName(toString(c), "--background"), c);
  try {
    (void)backgroundChoiceFromName("lawn", "--background");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--background"), std::string::npos) << e.what();
  }
  LookOptions o;
  o.light_temperature_k = {7000.0, 3000.0};
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("LookOptions.light_temperature_k"), std::string::npos)
        << e.what();
  }
  o = {};
  o.auto_exposure_target = 1.5;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.exposure_instants = 4;  // even: no instant at the stamp
  try {
    o.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("LookOptions.exposure_instants"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(LookOptions{}.validate());
}

}  // namespace
}  // namespace sarpd::sim
