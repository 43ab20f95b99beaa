#include <limits>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/opacity.hpp>

namespace sarpd::teleop {
namespace {

TEST(Opacity, PaperValues) {
  // Paper §III-C: l_thresh = 5.3 mm, alpha_max = 0.8, r = 100 /m.
  const OpacityOptions o;
  EXPECT_EQ(o.l_thresh_m, 0.0053);
  EXPECT_EQ(o.alpha_max, 0.8);
  EXPECT_EQ(o.r_per_m, 100.0);
  EXPECT_NEAR(opacity(0.0), 0.0, 1e-12);
  EXPECT_NEAR(opacity(0.0053), 0.0, 1e-12);
  EXPECT_NEAR(opacity(0.0093), 0.4, 1e-12);
  EXPECT_NEAR(opacity(0.0133), 0.8, 1e-12);
  EXPECT_NEAR(opacity(1.0), 0.8, 1e-12);
}

TEST(Opacity, FromPositionsUsesTheDistance) {
  const geometry::Vec3 shown(0.01, 0.02, 0.10);
  const geometry::Vec3 target = shown + geometry::Vec3(0.0, 0.0093, 0.0);
  EXPECT_NEAR(opacity(target, shown), 0.4, 1e-12);
  EXPECT_NEAR(opacity(shown, target), 0.4, 1e-12);
}

TEST(Opacity, NeverNan) {
  EXPECT_EQ(opacity(std::numeric_limits<double>::quiet_NaN()), 0.8);
  EXPECT_EQ(opacity(std::numeric_limits<double>::infinity()), 0.8);
  EXPECT_EQ(opacity(-1.0), 0.0);
}

TEST(Opacity, ValidateNamesTheField) {
  auto expectField = [](OpacityOptions o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("OpacityOptions." + field), std::string::npos)
          << e.what();
    }
  };
  expectField({-0.001, 0.8, 100.0}, "l_thresh_m");
  expectField({0.0053, 1.5, 100.0}, "alpha_max");
  expectField({0.0053, 0.8, std::numeric_limits<double>::quiet_NaN()}, "r_per_m");
  EXPECT_NO_THROW(OpacityOptions{}.validate());
}

}  // namespace
}  // namespace sarpd::teleop
