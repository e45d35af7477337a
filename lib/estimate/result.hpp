// The result both estimators produce (and the simulator's ground truth, backend "truth"): the fields
// of the result JSON of the conventions.
#pragma once

#include <Eigen/Core>
#include <cstdint>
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
  double sigma_line_delay = 0.0;                // s/row; 0 when not estimated
  Eigen::VectorXd sigma_camera_params;          // 1-sigma of camera->params() (empty: not estimated)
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

// Score (Rao, Lagrange-multiplier) test of one parameter group the fit held fixed, at the final
// estimate: from one linearisation of the model with every group free, the frame states eliminated
// (Schur complement S, reduced gradient s), E the estimated parameters and G the group:
//   statistic = s^T S_{E+G}^-1 s - s_E^T S_EE^-1 s_E   (= s_G^T (S^-1)_GG s_G when s_E = 0),
// chi-square with `dof` degrees of freedom when the group's fixed value is right. step: the group's
// part of the Gauss-Newton step of the model extended by G alone (components and units as in
// parameter_groups.hpp); estimate: the group's value after that step (for the rotation groups and
// gravity_direction, whose values are rotations: the perturbation itself).
struct ScoreTest {
  std::string name;           // param_group_name()
  int dof = 0;
  double statistic = 0.0;
  Eigen::VectorXd step;
  Eigen::VectorXd estimate;
};

// The cost at the estimate in its parts (each a sum of squared whitened residuals, before any
// robust loss, with its number of rows), so that a noise-scale likelihood ratio can be formed: a
// density scaled by s divides its part by s^2. The inertial terms of each interval are whitened by
// the Cholesky factor of their covariance in the order (attitude, position, velocity): the attitude
// rows (3) carry the gyro white noise alone, the position and velocity rows (6) given the attitude
// the accelerometer white noise (and the gyro noise's share that the attitude does not explain).
// A part's expectation is NOT its row count: the frame states (15 per frame against 15 inertial
// rows per interval) absorb most of the inertial residual, so a noise scale estimated from the
// parts with the states as free parameters is biased low (Neyman-Scott); calibrate a statistic on
// data simulated from the fit, or refit with CalibrationOptions::imu_noise_scale.
struct CostParts {
  double visual = 0.0;
  int visual_rows = 0;
  double gyro_white = 0.0;        // attitude rows
  int gyro_white_rows = 0;
  double accel_white = 0.0;       // position and velocity rows given the attitude
  int accel_white_rows = 0;
  double gyro_bias_walk = 0.0;
  int gyro_bias_walk_rows = 0;
  double accel_bias_walk = 0.0;
  int accel_bias_walk_rows = 0;
  double visual_robust = 0.0;     // the visual part after the robust loss (= visual without one)
};

// Per-corner, per-interval and per-frame residuals and states at the estimate
// (CalibrationOptions::keep_residual_details), enough to compute statistics and to simulate from
// the fitted model.
struct CornerResidual {
  int frame = 0;              // index into ResidualDetails::frames
  int64_t t_ns = 0;           // the frame's camera stamp
  int32_t point_id = 0;
  double u = 0.0, v = 0.0;    // measured, px
  double du = 0.0, dv = 0.0;  // (projected - measured) / pixel_sigma_px
  double weight = 1.0;        // robust-loss weight (1 without one)
};
struct ImuIntervalResidual {
  int64_t t_start_ns = 0;     // camera stamp of the interval's first frame (the interval ends at the next frame)
  Eigen::Vector3d gyro_white = Eigen::Vector3d::Zero();        // whitened attitude rows
  Eigen::Matrix<double, 6, 1> accel_white = Eigen::Matrix<double, 6, 1>::Zero();  // position, velocity given attitude
  Eigen::Vector3d gyro_bias_walk = Eigen::Vector3d::Zero();    // (b_g,k - b_g,k-1) / sigma
  Eigen::Vector3d accel_bias_walk = Eigen::Vector3d::Zero();   // (b_a,k - b_a,k-1) / sigma
};
struct FrameStateEstimate {
  int64_t t_ns = 0;           // camera stamp (the state is at t_ns + timeshift_cam_imu on the IMU clock)
  Eigen::Matrix3d R_W_B = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero();  // W's origin at the target's (conventions)
  Eigen::Vector3d v_W_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
};
struct ResidualDetails {
  std::vector<CornerResidual> corners;
  std::vector<ImuIntervalResidual> imu_intervals;
  std::vector<FrameStateEstimate> frames;
  Eigen::Matrix3d R_W_T = Eigen::Matrix3d::Identity();  // the target's orientation in W
};

// ekf-pem: the normalised innovations (Hol 2010 eq. 29) on the validation part of the data (Hol
// 2010 Sec. 5, Fig. 7); estimate/ekf_validation.hpp defines each statistic.
struct InnovationStatistics {
  int count = 0;                      // normalised innovations (2 per corner)
  int frames = 0;                     // validation frames
  double mean = 0.0;
  double variance = 0.0;              // 1 for a correct model
  int whiteness_lags = 0;             // m of the Ljung-Box statistic
  double whiteness_q = 0.0;           // ~ chi-square(m) for white innovations
  double whiteness_q_critical = 0.0;  // its 95 % quantile
  double whiteness_p = 1.0;           // P(chi-square(m) > whiteness_q): small when not white
  // The Gaussian predictive log-likelihood per value, -1/2 mean(eps_i^2 + ln s_i + ln 2 pi) with s_i
  // the innovation variance in px^2: larger is better (compares noise models on held-out data).
  double log_likelihood = 0.0;
  std::vector<double> histogram_edges;     // bins + 1 edges
  std::vector<int> histogram_counts;       // per bin
  std::vector<double> histogram_expected;  // N(0, 1) counts per bin for `count` values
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
  // ekf-pem: the validation part's normalised innovations at the estimate and at the initial guess.
  InnovationStatistics validation_innovations;
  InnovationStatistics validation_innovations_initial;
  CostParts cost_parts;                 // batch-ml
  // batch-ml: ln det of the whitened information matrix J^T J over the frame states and the estimated
  // parameters at the estimate (with the cost and the noise terms, a Laplace approximation of the
  // marginal likelihood: diagnose/bias_walk_test.hpp).
  double log_det_information = 0.0;
  std::vector<ScoreTest> score_tests;   // batch-ml with CalibrationOptions::score_tests: every group not estimated
  std::optional<ResidualDetails> details;  // batch-ml with CalibrationOptions::keep_residual_details
};

}  // namespace vic
