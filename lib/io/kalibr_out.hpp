// Kalibr's output files of kalibr_calibrate_imu_camera, from a vic result: camchain-imucam.yaml,
// imu.yaml (Kalibr's imu-*.yaml: noise and the scale-misalignment intrinsics) and
// results-imucam.txt; and the intrinsics read back from such an imu.yaml.
//
// Kalibr's scale-misalignment IMU model (IccSensors.py, IccScaledMisalignedImu) in Kalibr's IMU
// frame i:  a~ = M_accel a_i + b_a,  w~ = M_gyro C_gyro_i w_i + A C_gyro_i a_i + b_g,
// with M_accel and M_gyro lower triangular, A full (g-sensitivity) and C_gyro_i the rotation from i
// to the gyroscope frame. M_accel lower triangular makes i the accelerometer triad's frame. vic's
// model (conventions, Nikolic 2016 eq. 10) lives in the gyroscope triad's frame B:
//   a~ = S_a a_B + b_a,  w~ = S_g w_B + T_g a_B + b_g,  S_g lower triangular, S_a full.
// With a_i = R_i_B a_B the two agree when
//   S_a = M_accel R_i_B  (S_a = L Q: L lower triangular with a positive diagonal, Q a rotation),
//   M_accel = L,  R_i_B = Q,  C_gyro_i = R_i_B^T,  M_gyro = S_g,  A = T_g,
// and Kalibr's camera extrinsics are those of frame i: T_cam_i = T_cam_B T_B_i with
// T_B_i = (R_i_B^T, 0) (the triads share their origin). Back from any Kalibr file:
//   S_g = M_gyro, T_g = A, S_a = M_accel C_gyro_i^T, R_cam_B = R_cam_i C_gyro_i^T, t_cam_B = t_cam_i.
// For vic's calibrated model S_a = I, so i = B and Kalibr's model "calibrated" is written.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "estimate/result.hpp"
#include "models/dataset.hpp"
#include "models/imu_model.hpp"

namespace vic {

// Kalibr's scale-misalignment intrinsics (identity / zero for its model "calibrated").
struct KalibrImuIntrinsics {
  Eigen::Matrix3d M_accel = Eigen::Matrix3d::Identity();   // lower triangular
  Eigen::Matrix3d M_gyro = Eigen::Matrix3d::Identity();    // lower triangular
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();             // (rad/s) / (m/s^2)
  Eigen::Matrix3d C_gyro_i = Eigen::Matrix3d::Identity();  // rotation from frame i to the gyroscope frame
};

// vic's intrinsics in Kalibr's terms (the decomposition above). Throws vic::Error
// (VIC_ERROR_INVALID_ARGUMENT) when S_a has det <= 0 or S_g is not lower triangular.
KalibrImuIntrinsics kalibr_imu_intrinsics(const ImuIntrinsics& imu);
// Kalibr's intrinsics in vic's terms (S_g = M_gyro, T_g = A, S_a = M_accel C_gyro_i^T).
ImuIntrinsics imu_intrinsics_from_kalibr(const KalibrImuIntrinsics& kalibr);
// T_cam_i of Kalibr from vic's T_cam_imu (T_cam_B), and back.
Eigen::Matrix4d kalibr_T_cam_imu(const Eigen::Matrix4d& T_cam_imu, const KalibrImuIntrinsics& kalibr);
Eigen::Matrix4d T_cam_imu_from_kalibr(const Eigen::Matrix4d& kalibr_T_cam_i, const KalibrImuIntrinsics& kalibr);

// What an imu.yaml written by write_kalibr_outputs (or by Kalibr) holds for imu0.
struct KalibrImuFile {
  ImuNoise noise;
  std::string model;  // "calibrated" or "scale-misalignment"
  KalibrImuIntrinsics intrinsics;
  double time_offset = 0.0;
};
// Reads imu0 of an imu.yaml in Kalibr's output layout (imu0: {..., accelerometers: {M},
// gyroscopes: {A, C_gyro_i, M}, model}). Bad input: vic::Error(VIC_ERROR_BAD_INPUT, "FILE:LINE: ...").
KalibrImuFile read_kalibr_imu_file(const std::string& path);

// Kalibr's per-sample inertial errors (results-imucam.txt "Gyroscope error", "Accelerometer error":
// measured minus model-predicted rate and specific force at each IMU sample) for vic's batch-ml model,
// whose states sit at the frames and which integrates the IMU between them (Nikolic 2016 Sec. IV):
// the model-predicted measurement at a sample is the one of the most probable noise given the fit,
// so a sample's error is the MAP estimate (conditional mean) of its white noise given its interval's
// residual e_k at the estimate. Linearised, e_k = sum_j G_j n_j (Nikolic 2016 eqs. 18, 21): n_j is the
// mean white noise (gyro, accel; variance sigma^2 / h_j, sigma the imu.yaml densities) over step j of
// the integration, G_j its effect on e_k (the effect of a bias confined to step j, through the
// steps' transition matrices). Then
//   E[n_j | e_k] = (sigma^2 / h_j) G_j^T C_k^-1 e_k,   C_k = sum_j G_j (sigma^2 / h_j) G_j^T (~ Q_k),
// and a sample's error is the mean of that over the sample's window (between the midpoints to its
// neighbours), the noise a sample of density sigma carries at variance sigma^2 x rate (Kalibr's
// "discrete" noise): mean_l = (sigma^2 / H_l) sum_{j in l} G_j^T C_k^-1 e_k, H_l the window's covered
// length. Unchanged by a common scale of both densities. Only samples inside the solve's span of
// frames (IMU clock) are listed. Needs the result's residual details (one camera) and the dataset it
// was fitted to; throws vic::Error(VIC_ERROR_INVALID_ARGUMENT) without them or when the dataset's IMU
// samples do not span the frames.
struct KalibrImuSampleErrors {
  std::vector<int64_t> t_ns;            // the samples' stamps (IMU clock)
  std::vector<Eigen::Vector3d> gyro;    // rad/s, in the gyroscope's measurement axes
  std::vector<Eigen::Vector3d> accel;   // m/s^2, in the accelerometer's measurement axes
};
KalibrImuSampleErrors kalibr_imu_sample_errors(const CalibrationResult& result, const Dataset& dataset);

// The three files' text. The cameras are the result's (intrinsics: the result's camera model when it
// has one, else the dataset camera of the same name); the IMU noise is the dataset's. Throws
// vic::Error(VIC_ERROR_INVALID_ARGUMENT) when the result has no camera, a camera has no intrinsics
// or the dataset no IMU noise. results-imucam.txt's IMU error lines are those of
// kalibr_imu_sample_errors when the result has the residual details (with frames), else "n/a".
std::string kalibr_camchain_imucam_yaml(const CalibrationResult& result, const Dataset& dataset);
std::string kalibr_imu_yaml(const CalibrationResult& result, const Dataset& dataset);
std::string kalibr_results_text(const CalibrationResult& result, const Dataset& dataset);

// Writes DIR/camchain-imucam.yaml, DIR/imu.yaml and DIR/results-imucam.txt, each atomically
// (DIR created if missing). Throws vic::Error(VIC_ERROR_IO, "PATH: reason") when one cannot be
// written; the texts are all built before the first file is written.
void write_kalibr_outputs(const CalibrationResult& result, const Dataset& dataset, const std::string& dir);

}  // namespace vic
