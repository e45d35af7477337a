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
#include <string>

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

// The three files' text. The cameras are the result's (intrinsics: the result's camera model when it
// has one, else the dataset camera of the same name); the IMU noise is the dataset's. Throws
// vic::Error(VIC_ERROR_INVALID_ARGUMENT) when the result has no camera, a camera has no intrinsics
// or the dataset no IMU noise.
std::string kalibr_camchain_imucam_yaml(const CalibrationResult& result, const Dataset& dataset);
std::string kalibr_imu_yaml(const CalibrationResult& result, const Dataset& dataset);
std::string kalibr_results_text(const CalibrationResult& result, const Dataset& dataset);

// Writes DIR/camchain-imucam.yaml, DIR/imu.yaml and DIR/results-imucam.txt, each atomically
// (DIR created if missing). Throws vic::Error(VIC_ERROR_IO, "PATH: reason") when one cannot be
// written; the texts are all built before the first file is written.
void write_kalibr_outputs(const CalibrationResult& result, const Dataset& dataset, const std::string& dir);

}  // namespace vic
