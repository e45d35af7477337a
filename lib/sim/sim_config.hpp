// The simulator's configuration: every key of the `vic simulate` YAML file with its default
// (units in the comments; the README's "Simulator configuration" section documents the same keys).
// Frames, signs and the IMU model are those of conventions.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "models/imu_model.hpp"
#include "models/target.hpp"
#include "sim/trajectory.hpp"

namespace vic {

// IMU data the simulator records before the first and after the last exposure (s).
constexpr double kSimEdgeMarginS = 0.1;

// The true camera, in camchain.yaml's keys (default: EuRoC cam0).
struct SimCamera {
  std::string camera_model = "pinhole";
  std::string distortion_model = "radtan";
  std::vector<double> intrinsics{458.654, 457.296, 367.215, 248.375};
  std::vector<double> distortion_coeffs{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  int width = 752;   // px
  int height = 480;  // px
};

// What the WRITTEN camchain.yaml gets wrong about the true camera (default: nothing).
struct CamchainError {
  double focal_scale = 1.0;                                                 // written focal = true x this
  Eigen::Vector2d principal_point_offset_px = Eigen::Vector2d::Zero();      // added to the written (cu, cv)
  std::vector<double> distortion_delta;  // added to the written distortion_coeffs (empty: none)
};

// An extra first-order Gauss-Markov bias component, not in the stated noise model:
//   beta_{k+1} = phi beta_k + sigma sqrt(1 - phi^2) n,  phi = exp(-dt / correlation_time), beta_0 ~ N(0, sigma^2).
struct BiasInstability {
  double gyro_sigma = 0.0;                // rad/s (stationary std; 0 = off)
  double gyro_correlation_time_s = 5.0;   // s
  double accel_sigma = 0.0;               // m/s^2 (stationary std; 0 = off)
  double accel_correlation_time_s = 5.0;  // s
};

struct SimConfig {
  uint64_t seed = 1;
  double duration_s = 20.0;           // s, the IMU recording's length
  double imu_rate_hz = 200.0;         // Hz
  double camera_rate_hz = 20.0;       // Hz
  double timeshift_cam_imu = 0.0;     // s, t_imu = t_cam + timeshift_cam_imu
  double line_delay = 0.0;            // s/row: row v is exposed at t_stamp + (v - H/2) line_delay
  double static_start_s = 0.0;        // s at rest before the motion ramps in
  TrajectoryConfig trajectory;
  SimCamera camera;
  CamchainError camchain_error;
  Target target;                      // default: AprilGrid 6x6, tagSize 0.088 m, tagSpacing 0.3, 2 border bits
  double target_tilt_rad = 0.05;      // rad, about the target's x axis (its top leans away from the viewer)
  double target_roll_rad = 0.02;      // rad, about the target's normal
  Eigen::Matrix4d T_cam_imu = default_T_cam_imu();
  ImuNoise imu_noise;                 // as stated in the written imu.yaml; its update_rate is not used
                                      // (the written imu.yaml states imu_rate_hz)
  double imu_noise_scale = 1.0;       // the actual white-noise and random-walk densities = stated x this
  BiasInstability bias_instability;
  Eigen::Vector3d gyro_bias{0.004, -0.006, 0.008};  // rad/s at t = 0
  Eigen::Vector3d accel_bias{0.03, -0.05, 0.08};    // m/s^2 at t = 0
  Eigen::Matrix3d S_g = Eigen::Matrix3d::Identity();  // lower triangular
  Eigen::Matrix3d T_g = Eigen::Matrix3d::Zero();      // rad/s per m/s^2
  Eigen::Matrix3d S_a = Eigen::Matrix3d::Identity();
  double pixel_noise_px = 0.3;        // px, std per axis
  double outlier_fraction = 0.0;      // share of corners replaced by outliers
  double outlier_magnitude_px = 20.0; // px: an outlier lies [m/2, m] from the true corner
  double gravity = 9.81;              // m/s^2, g_W = (0, 0, -gravity)
  bool noise_free = false;            // true: no IMU noise, bias walk or instability, pixel noise, outliers
  // Rendered images (sim/render_frames.hpp): every frame's image in mav0/cam0/data/ and data.csv.
  bool images = false;
  double image_blur_px = 0.7;         // px, Gaussian optical blur of the images
  double image_noise = 2.0;           // grey levels, additive Gaussian noise of the images (0 if noise_free)
  double image_vignetting = 0.0;      // brightness lost at the image corners, in [0, 1)

  // EuRoC cam0's T_cam_imu: the inverse of its published T_imu_cam (Kalibr), rotation projected
  // onto SO(3).
  static Eigen::Matrix4d default_T_cam_imu();
};

// Parses a YAML configuration (every key optional; unknown keys are errors). `name` names the text
// in messages: vic::Error(VIC_ERROR_BAD_INPUT, "NAME:LINE: key: reason"). Empty text gives the
// defaults. The result has passed validate_sim_config.
SimConfig parse_sim_config(const std::string& yaml_text, const std::string& name);

// Checks every value and their combinations; throws vic::Error(VIC_ERROR_BAD_INPUT, "key: reason").
void validate_sim_config(const SimConfig& config);

}  // namespace vic
