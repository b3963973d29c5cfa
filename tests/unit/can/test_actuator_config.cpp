#include <gtest/gtest.h>

#include "drivers/can/actuator_config.hpp"

namespace hesa::can {
namespace {

TEST(ActuatorConfig, ModelTableDefaultsAreTheReferenceRows) {
  AkModelTable t;
  EXPECT_EQ(t[AkModel::kAk80_9].torque_limit_nm, 18.0);
  EXPECT_EQ(t[AkModel::kAk60_6].torque_limit_nm, 15.0);
  EXPECT_EQ(t[AkModel::kAk70_10].torque_limit_nm, 25.0);
  EXPECT_EQ(t[AkModel::kAk10_9].torque_limit_nm, 65.0);
  const AkMitRanges r = t[AkModel::kAk10_9].ranges();
  EXPECT_EQ(r.torque_min_nm, -65.0);
  EXPECT_EQ(r.position_max_rad, 12.5);
  EXPECT_EQ(r.kp_min_nm_rad, 0.0);
}

TEST(ActuatorConfig, SchemaHasEveryKeyWithItsDefault) {
  CanConfig c;
  schema::Section root("can", "CAN side");
  describe(root, c);
  ASSERT_NE(root.find_field("interface"), nullptr);
  const schema::Section* models = root.find_section("ak_models");
  ASSERT_NE(models, nullptr);
  for (auto key : kAkModelKeys) {
    const schema::Section* m = models->find_section(std::string(key));
    ASSERT_NE(m, nullptr) << key;
    ASSERT_NE(m->find_field("torque_limit_nm"), nullptr);
  }
  EXPECT_EQ(*models->find_section("ak70_10")->find_field("torque_limit_nm")->default_number, 25.0);
  const schema::Section* left = root.find_section("actuators")->find_section("left");
  ASSERT_NE(left, nullptr);
  EXPECT_TRUE(left->optional());
  const schema::Section* co = left->find_section("cia402");
  ASSERT_NE(co, nullptr);
  EXPECT_TRUE(co->find_field("heartbeat_period_ms")->safety);
  EXPECT_EQ(co->find_field("heartbeat_period_ms")->max, 10.0) << "S15: producer <= 10 ms";
  ASSERT_NE(left->find_section("transmission")->find_field("gear_ratio"), nullptr);
}

}  // namespace
}  // namespace hesa::can
