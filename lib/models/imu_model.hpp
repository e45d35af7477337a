// IMU measurement model of the conventions (Nikolic 2016 eq. 10):
//   gyro:  w~ = S_g w_B + T_g a_B + b_g + n_g    (S_g = K_g M_g lower triangular, T_g full 3x3)
//   accel: a~ = S_a a_B + b_a + n_a              (S_a = K_a M_a full 3x3)
// with w_B the angular rate of B w.r.t. W in B and a_B = R_B_W (a_W - g_W) the specific force in B.
#pragma once

#include <Eigen/Core>
#include <string>

#include "vic/vic.h"

namespace vic {

struct ImuIntrinsics {
  Eigen::Matrix3d S_g = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d T_g = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d S_a = Eigen::Matrix3d::Identity();

  Eigen::Vector3d gyro(const Eigen::Vector3d& w_B, const Eigen::Vector3d& a_B,
                       const Eigen::Vector3d& b_g) const {
    return S_g * w_B + T_g * a_B + b_g;
  }
  Eigen::Vector3d accel(const Eigen::Vector3d& a_B, const Eigen::Vector3d& b_a) const {
    return S_a * a_B + b_a;
  }
};

// Kalibr imu.yaml noise: continuous-time densities; discrete std per sample = density * sqrt(rate).
struct ImuNoise {
  double gyroscope_noise_density = 1.6968e-04;      // rad/s/sqrt(Hz)
  double gyroscope_random_walk = 1.9393e-05;        // rad/s^2/sqrt(Hz)
  double accelerometer_noise_density = 2.0e-3;      // m/s^2/sqrt(Hz)
  double accelerometer_random_walk = 3.0e-3;        // m/s^3/sqrt(Hz)
  double update_rate = 200.0;                       // Hz
};

// "calibrated", "scale-misalignment", "scale-misalignment-gsens"; nullptr for an unknown value.
const char* imu_model_name(vic_imu_model model);
// Parses the CLI/JSON name; returns false for an unknown name.
bool imu_model_from_name(const std::string& name, vic_imu_model* model);

}  // namespace vic
