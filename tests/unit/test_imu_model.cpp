// IMU model names (conventions: --imu-model / JSON imu_model) and the measurement equations.
#include <gtest/gtest.h>

#include <string>

#include "models/imu_model.hpp"

namespace vic {
namespace {

TEST(ImuModel, NamesRoundTrip) {
  EXPECT_STREQ(imu_model_name(VIC_IMU_CALIBRATED), "calibrated");
  EXPECT_STREQ(imu_model_name(VIC_IMU_SCALE_MISALIGNMENT), "scale-misalignment");
  EXPECT_STREQ(imu_model_name(VIC_IMU_SCALE_MISALIGNMENT_GSENS), "scale-misalignment-gsens");
  EXPECT_EQ(imu_model_name(static_cast<vic_imu_model>(42)), nullptr);
  for (const vic_imu_model m : {VIC_IMU_CALIBRATED, VIC_IMU_SCALE_MISALIGNMENT, VIC_IMU_SCALE_MISALIGNMENT_GSENS}) {
    vic_imu_model parsed = VIC_IMU_CALIBRATED;
    ASSERT_TRUE(imu_model_from_name(imu_model_name(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  vic_imu_model untouched = VIC_IMU_SCALE_MISALIGNMENT;
  EXPECT_FALSE(imu_model_from_name("Calibrated", &untouched));
  EXPECT_FALSE(imu_model_from_name("", &untouched));
  EXPECT_FALSE(imu_model_from_name("scale-misalignment ", &untouched));
  EXPECT_EQ(untouched, VIC_IMU_SCALE_MISALIGNMENT);
}

TEST(ImuModel, MeasurementEquations) {
  // Nikolic 2016 eq. 10 with hand-picked matrices: w~ = S_g w + T_g a + b_g, a~ = S_a a + b_a.
  ImuIntrinsics m;
  m.S_g << 1.01, 0, 0, 0.002, 0.99, 0, -0.001, 0.003, 1.02;
  m.T_g << 0.001, 0, 0, 0, 0.002, 0, 0, 0, 0.003;
  m.S_a << 1.0, 0.01, 0, 0, 1.0, 0, 0, 0, 2.0;
  const Eigen::Vector3d w(0.1, -0.2, 0.3), a(0.0, 0.0, 9.81), bg(0.01, 0.02, 0.03), ba(0.1, 0.2, 0.3);
  const Eigen::Vector3d gyro = m.gyro(w, a, bg);
  EXPECT_NEAR(gyro.x(), 1.01 * 0.1 + 0.01, 1e-15);
  EXPECT_NEAR(gyro.y(), 0.002 * 0.1 - 0.99 * 0.2 + 0.02, 1e-15);
  EXPECT_NEAR(gyro.z(), -0.001 * 0.1 - 0.003 * 0.2 + 1.02 * 0.3 + 0.003 * 9.81 + 0.03, 1e-15);
  const Eigen::Vector3d acc = m.accel(a, ba);
  EXPECT_NEAR(acc.x(), 0.1, 1e-15);
  EXPECT_NEAR(acc.y(), 0.2, 1e-15);
  EXPECT_NEAR(acc.z(), 2.0 * 9.81 + 0.3, 1e-14);
  // The calibrated model is the identity.
  const ImuIntrinsics ideal;
  EXPECT_EQ(ideal.gyro(w, a, Eigen::Vector3d::Zero()), w);
  EXPECT_EQ(ideal.accel(a, Eigen::Vector3d::Zero()), a);
}

}  // namespace
}  // namespace vic
