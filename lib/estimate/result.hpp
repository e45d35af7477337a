// The result both estimators produce (and the simulator's ground truth, backend "truth"): the fields
// of the result JSON of the conventions.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/camera.hpp"
#include "models/imu_model.hpp"

namespace vic {

struct CameraCalibration {
  std::string name = "cam0";
  Eigen::Matrix4d T_cam_imu = Eigen::Matrix4d::Identity();
  double timeshift_cam_imu = 0.0;               // s, t_imu = t_cam + timeshift_cam_imu
  std::optional<double> line_delay;             // s/row; empty when not modelled
  Eigen::Vector3d sigma_rotation_rad = Eigen::Vector3d::Zero();   // of d in R = R^ Exp(d)
  Eigen::Vector3d sigma_translation_m = Eigen::Vector3d::Zero();  // of p_imu_cam
  double sigma_timeshift_s = 0.0;               // 0 when not estimated
  Eigen::Matrix<double, 6, 6> cov_extrinsic = Eigen::Matrix<double, 6, 6>::Zero();  // (d, p_imu_cam)
  std::shared_ptr<const CameraModel> camera;    // the intrinsics used (refined if estimated)
};

struct CalibrationResult {
  std::string backend = "batch-ml";
  vic_imu_model imu_model = VIC_IMU_CALIBRATED;
  bool converged = false;
  int iterations = 0;
  double runtime_s = 0.0;
  std::vector<CameraCalibration> cameras;
  ImuIntrinsics imu;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();       // mean over the dataset
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();      // mean over the dataset
  Eigen::Vector3d gravity_target = Eigen::Vector3d(0, 0, -9.81);  // g in T
  double reprojection_rms_px = 0.0;
  double normalized_cost = 0.0;
};

}  // namespace vic
