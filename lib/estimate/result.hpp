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

// How well the data determine one parameter group (parameter_groups.hpp), from the marginal
// covariance of the estimated parameters (the inverse of their Schur-complement information).
struct ParameterGroupReport {
  std::string name;                   // param_group_name()
  int dimension = 0;
  bool estimated = false;             // false: held fixed (the fields below are then zero / true)
  Eigen::VectorXd sigma;              // 1-sigma of each component, in the group's units
  double worst_sigma = 0.0;           // 1-sigma along the group's worst-determined direction
  Eigen::VectorXd worst_direction;    // that direction (unit vector in the group's components)
  double threshold = 0.0;             // worst_sigma above this: not observable
  bool observable = true;
  std::string missing_motion;         // what motion would determine the group (when not observable)
};

// Inertial residual statistics of the batch-ml estimator: per-interval errors of the predicted
// attitude and velocity divided by the interval's length, i.e. the mean angular-rate and
// specific-force errors over each frame interval (RMS per axis).
struct ImuResidualStatistics {
  double gyro_rms_rad_s = 0.0;
  double accel_rms_m_s2 = 0.0;
  double normalized_cost = 0.0;  // inertial part of the cost per inertial residual row
};

// Where the estimator's time went (s); runtime_s is their sum plus bookkeeping.
struct CalibrationTiming {
  double initialisation_s = 0.0;  // camera-only check, time shift, rotation, states
  double integration_s = 0.0;     // IMU integration with Phi, Q, J (all iterations)
  double linearisation_s = 0.0;   // visual Jacobians and the normal equations (all iterations)
  double solve_s = 0.0;           // sparse factorisation and Schur complement (all iterations)
  double covariance_s = 0.0;      // marginal covariance and observability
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

  // batch-ml diagnostics (zero / empty for other backends).
  double pixel_sigma_px = 0.0;          // corner noise used: estimated by the camera-only check unless given
  int outliers_removed = 0;             // spurious corners removed by the camera-only check
  int frames_used = 0;                  // frames in the solve
  int frames_dropped = 0;               // frames without a usable pose or outside the IMU's span
  double visual_normalized_cost = 0.0;  // visual part of the cost per visual residual row
  ImuResidualStatistics imu_residuals;
  std::vector<ParameterGroupReport> observability;  // every group, estimated or not
  // Marginal covariance of the estimated parameters, in the order of parameter_names (each
  // "group[i]", components and units as in estimate/parameter_groups.hpp).
  std::vector<std::string> parameter_names;
  Eigen::MatrixXd parameter_covariance;
  // 1-sigma of each entry of S_g, T_g, S_a (0 where not estimated) and of the target tilt (rad).
  Eigen::Matrix3d sigma_S_g = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d sigma_T_g = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d sigma_S_a = Eigen::Matrix3d::Zero();
  Eigen::Vector2d sigma_gravity_direction_rad = Eigen::Vector2d::Zero();
  CalibrationTiming timing;
};

}  // namespace vic
