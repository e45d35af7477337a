// The simulator: a dataset (IMU samples, corner frames, the written camchain, imu.yaml and
// target.yaml) and its ground truth from a SimConfig, with every effect of conventions.md.
//
// Clocks. The IMU clock is true time: IMU sample k is taken at t_k = k / imu_rate_hz (s, 0 at the
// first sample) and stamped kSimEpochNs + t_k. A camera frame stamped t_cam was exposed, on the IMU
// clock, at t_cam + timeshift_cam_imu (conventions: t_imu = t_cam + timeshift_cam_imu), row v at
// t_cam + timeshift_cam_imu + (v - H/2) line_delay. Frames come at camera_rate_hz with every row's
// exposure inside [kSimEdgeMarginS, duration_s - kSimEdgeMarginS] of the IMU clock, so the IMU starts
// before the first exposure and ends after the last. All arithmetic is in double seconds relative
// to kSimEpochNs.
//
// IMU (Nikolic 2016 eq. 10, conventions "IMU model"): at each sample
//   gyro  = S_g w_B + T_g a_B + b_g + n_g,   accel = S_a a_B + b_a + n_a,   a_B = R_B_W (a_W - g_W)
// with n ~ N(0, (density x imu_noise_scale)^2 x imu_rate_hz) per axis; the biases are b0 + a random
// walk, b_{k+1} = b_k + random_walk x imu_noise_scale x sqrt(t_{k+1} - t_k) n (Nikolic 2016 eq. 9 with
// tau = infinity), plus the optional Gauss-Markov bias instability of SimConfig.
//
// Corners: every target point is projected through the TRUE camera at the pose of its exposure time
// (rolling shutter: the row / time fixed point solved per point); a point is kept when it lies in
// front of the camera, on the printed side of the target, inside the image and in the model's domain.
// An AprilGrid tag is detected only with all four corners, a checkerboard only whole; frames with
// fewer than kSimMinCornersPerFrame corners are absent. Then each corner gets N(0, pixel_noise_px^2)
// per axis, or, with probability outlier_fraction, is replaced by an outlier [m/2, m] px from the
// true corner (m = outlier_magnitude_px) in a uniform direction, clamped to the image. The written
// camchain holds the camera with camchain_error applied.
//
// Determinism: each random effect draws from its own stream (sim/random_stream.hpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimate/result.hpp"
#include "models/camera.hpp"
#include "models/dataset.hpp"
#include "sim/sim_config.hpp"
#include "sim/trajectory.hpp"

namespace vic {

constexpr int64_t kSimEpochNs = 1400000000000000000;  // stamp of the first IMU sample (EuRoC-like epoch)
constexpr int kSimMinCornersPerFrame = 8;

struct GroundTruthState {
  int64_t t_ns = 0;  // IMU stamp
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero(), v_W_B = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_W_B = Eigen::Quaterniond::Identity();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero(), b_a = Eigen::Vector3d::Zero();  // the biases at t_ns
};

struct SimOutput {
  Dataset dataset;           // camera = the written (camchain_error) camera; imu_noise = the stated noise
  // backend "truth", imu_model by which effects are on, the true camera, biases as means over the
  // dataset, reprojection_rms_px = RMS of the pixel errors added (per coordinate, outliers included).
  CalibrationResult truth;
  Eigen::Matrix4d T_W_T = Eigen::Matrix4d::Identity();
  std::vector<GroundTruthState> ground_truth;  // at every IMU stamp
  SimConfig config;                            // what was simulated
};

// The pieces of a simulation, for the renderer and for tests.
// T_W_T: T's origin is W's origin; the target stands vertically (its y axis up, its normal z toward
// the viewer), tilted by target_tilt_rad about its x axis (> 0: facing up; pi/2: lying face-up) and
// rolled by target_roll_rad about its normal. A checkerboard's T is then turned by pi about its x
// axis (y down, z into the board away from the viewer), as the detector numbers its corners.
Eigen::Matrix4d sim_T_world_target(const SimConfig& config);
// The body trajectory: the camera looks at the target's centre from its front, upright relative to
// the tilted (unrolled) target.
Trajectory sim_trajectory(const SimConfig& config);
std::unique_ptr<CameraModel> sim_true_camera(const SimConfig& config);
std::unique_ptr<CameraModel> sim_written_camera(const SimConfig& config);  // camchain_error applied
// The stamps (camera clock, ns) of every frame, with or without the target in view.
std::vector<int64_t> sim_camera_stamps_ns(const SimConfig& config);
// Seconds on the IMU clock of a stamp (t_ns - kSimEpochNs) / 1e9; a camera stamp's exposure time is
// sim_time_s(t_cam_ns) + timeshift_cam_imu.
inline double sim_time_s(int64_t t_ns) { return static_cast<double>(t_ns - kSimEpochNs) / 1e9; }

// Validates the configuration (vic::Error(VIC_ERROR_BAD_INPUT, "key: reason")) and simulates; also
// VIC_ERROR_BAD_INPUT when no frame sees the target.
SimOutput simulate(const SimConfig& config);

// Writes the dataset folder (io/euroc.hpp write_dataset), OUT_DIR/truth.yaml and
// OUT_DIR/mav0/state_groundtruth_estimate0/data.csv (EuRoC's ground-truth format, R = W, S = B),
// each atomically. truth.yaml: seed, T_cam_imu, timeshift_cam_imu, line_delay, S_g, T_g, S_a,
// gyro_bias, accel_bias (means), gravity_target, gravity, T_world_target, camera (the true camera
// in camchain keys), imu_model, and the actual noise: imu_noise (stated x imu_noise_scale, 0 when
// noise_free), bias_instability, pixel_noise_px, outlier_fraction.
void write_simulation(const SimOutput& out, const std::string& out_dir);

}  // namespace vic
