// The real EuRoC imu_april cam0 sequence of shared/data and the calibrations others obtained from
// it (shared/data/README.md), for the tests and benchmarks that compare against them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdlib>
#include <string>

namespace vic::test {

// The dataset folder: $VIC_SHARED_DATA_DIR, else the build's VIC_SHARED_DATA_DIR (../shared/data).
inline std::string euroc_dir() {
  const char* env = std::getenv("VIC_SHARED_DATA_DIR");
  return std::string(env != nullptr ? env : VIC_SHARED_DATA_DIR) + "/euroc-imu-april-cam0";
}

// EuRoC's cam0 sensor.yaml (Kalibr): T_imu_cam, i.e. T_B_C.
inline Eigen::Matrix4d euroc_T_imu_cam() {
  Eigen::Matrix4d T;
  T << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0, 0,
      0, 1;
  return T;
}

// basalt's calibration of the same sequence: R_imu_cam (quaternion w, x, y, z) and p_imu_cam (m).
inline Eigen::Matrix3d basalt_R_imu_cam() {
  return Eigen::Quaterniond(0.71231, -0.00724, 0.00754, 0.70178).normalized().toRotationMatrix();
}
inline Eigen::Vector3d basalt_p_imu_cam() { return Eigen::Vector3d(-0.01677, -0.06894, 0.00514); }

}  // namespace vic::test
