#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/viewer/viewer_app.hpp>

namespace sarpd::viewer {
namespace {

TEST(ConditionSettings, NamesOfThePapersConditionsSetPredictionAndDelay) {
  const auto d0 = conditionSettings("no-sarpd-d0");
  ASSERT_TRUE(d0);
  EXPECT_FALSE(d0->prediction);
  EXPECT_DOUBLE_EQ(d0->delay_s, 0.0);
  const auto off = conditionSettings("no-sarpd-d1");
  ASSERT_TRUE(off);
  EXPECT_FALSE(off->prediction);
  EXPECT_DOUBLE_EQ(off->delay_s, 1.0);
  const auto on = conditionSettings("sarpd-d0.56");
  ASSERT_TRUE(on);
  EXPECT_TRUE(on->prediction);
  EXPECT_DOUBLE_EQ(on->delay_s, 0.56);
  EXPECT_FALSE(conditionSettings("sarpd"));
  EXPECT_FALSE(conditionSettings("sarpd-d1s"));
  EXPECT_FALSE(conditionSettings("baseline"));
}

TEST(ViewerAppOptions, BadFieldsAreNamed) {
  ViewerAppOptions o;
  o.window_scale = 0.0;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.session.delay_s = -1.0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ViewerOptions.delay_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace sarpd::viewer
