// The simulator's YAML configuration: defaults, every key, and "NAME:LINE: key: reason" errors.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <string>

#include "common/error.hpp"
#include "sim/sim_config.hpp"

namespace vic {
namespace {

// The message of the bad-input error that parsing `text` throws ("" if none).
std::string parse_error(const std::string& text) {
  try {
    parse_sim_config(text, "sim.yaml");
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT);
    return e.what();
  }
  return "";
}

TEST(SimConfig, EmptyTextGivesTheDefaults) {
  for (const char* text : {"", "# nothing here\n", "\n\n"}) {
    const SimConfig c = parse_sim_config(text, "sim.yaml");
    EXPECT_EQ(c.seed, 1u);
    EXPECT_EQ(c.duration_s, 20.0);
    EXPECT_EQ(c.imu_rate_hz, 200.0);
    EXPECT_EQ(c.camera_rate_hz, 20.0);
    EXPECT_EQ(c.timeshift_cam_imu, 0.0);
    EXPECT_EQ(c.line_delay, 0.0);
    EXPECT_EQ(c.camera.camera_model, "pinhole");
    EXPECT_EQ(c.camera.distortion_model, "radtan");
    EXPECT_EQ(c.camera.intrinsics, (std::vector<double>{458.654, 457.296, 367.215, 248.375}));
    EXPECT_EQ(c.target.type, VIC_TARGET_APRILGRID);
    EXPECT_EQ(c.target.rows, 6);
    EXPECT_EQ(c.target.tag_size, 0.088);
    EXPECT_EQ(c.imu_noise.gyroscope_noise_density, 1.6968e-04);
    EXPECT_EQ(c.imu_noise.accelerometer_random_walk, 3.0e-3);
    EXPECT_EQ(c.pixel_noise_px, 0.3);
    EXPECT_EQ(c.S_g, Eigen::Matrix3d::Identity());
    EXPECT_EQ(c.T_g, Eigen::Matrix3d::Zero());
    EXPECT_FALSE(c.noise_free);
  }
  // EuRoC cam0: p_imu_cam = (-21.64, -64.68, 9.81) mm.
  const Eigen::Matrix4d T = SimConfig::default_T_cam_imu();
  const Eigen::Vector3d p_imu_cam = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  EXPECT_LT((p_imu_cam - Eigen::Vector3d(-0.0216401454975, -0.064676986768, 0.00981073058949)).norm(), 1e-8);
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
}

TEST(SimConfig, EveryKeyIsRead) {
  const std::string text = R"(# a full configuration
seed: 18446744073709551615
duration_s: 12.5
imu_rate_hz: 400
camera_rate_hz: 25
timeshift_cam_imu: -0.0042
line_delay: 2.5e-5
static_start_s: 1.5
trajectory:
  type: sinusoid
  standoff_m: 0.9
  ramp_s: 0.5
  rotation_amplitude_rad: [0.1, 0.2, 0.3]
  rotation_frequency_hz: [0.4, 0.5, 0.6]
  rotation_phase_rad: [0.7, 0.8, 0.9]
  position_amplitude_m: [0.01, 0.02, 0.03]
  position_frequency_hz: [1.1, 1.2, 1.3]
  position_phase_rad: [1.4, 1.5, 1.6]
camera:
  camera_model: pinhole
  distortion_model: equidistant
  intrinsics: [190.97, 190.98, 254.93, 256.89]
  distortion_coeffs: [0.003, 0.0007, -0.002, 0.0002]
  resolution: [512, 511]
camchain_error:
  focal_scale: 1.002
  principal_point_offset_px: [1.5, -2]
  distortion_delta: [0.001, 0, 0, 0]
target:
  target_type: 'checkerboard'
  targetRows: 6
  targetCols: 7
  rowSpacingMeters: 0.06
  colSpacingMeters: 0.05
target_tilt_rad: -0.1
target_roll_rad: 3.14
T_cam_imu:
  - [0, -1, 0, 0.01]
  - [1, 0, 0, 0.02]
  - [0, 0, 1, 0.03]
  - [0, 0, 0, 1]
imu_noise:
  gyroscope_noise_density: 1e-4
  gyroscope_random_walk: 2e-5
  accelerometer_noise_density: 3e-3
  accelerometer_random_walk: 4e-3
  update_rate: 400.0
imu_noise_scale: 2
bias_instability:
  gyro_sigma: 1e-3
  gyro_correlation_time_s: 10
  accel_sigma: 1e-2
  accel_correlation_time_s: 20
gyro_bias: [0.1, 0.2, 0.3]
accel_bias: [-0.1, -0.2, -0.3]
S_g: [[1.01, 0, 0], [0.001, 0.99, 0], [0.002, 0.003, 1.02]]
T_g: [[1e-3, 0, 0], [0, 2e-3, 0], [0, 0, 3e-3]]
S_a: [[1.01, 0.001, 0], [0, 0.98, 0.002], [0.003, 0, 1.0]]
pixel_noise_px: 0.2
outlier_fraction: 0.01
outlier_magnitude_px: 30
gravity: 9.80665
noise_free: true
)";
  const SimConfig c = parse_sim_config(text, "sim.yaml");
  EXPECT_EQ(c.seed, 18446744073709551615ull);
  EXPECT_EQ(c.duration_s, 12.5);
  EXPECT_EQ(c.imu_rate_hz, 400.0);
  EXPECT_EQ(c.camera_rate_hz, 25.0);
  EXPECT_EQ(c.timeshift_cam_imu, -0.0042);
  EXPECT_EQ(c.line_delay, 2.5e-5);
  EXPECT_EQ(c.static_start_s, 1.5);
  EXPECT_EQ(c.trajectory.type, TrajectoryType::kSinusoid);
  EXPECT_EQ(c.trajectory.standoff_m, 0.9);
  EXPECT_EQ(c.trajectory.ramp_s, 0.5);
  EXPECT_EQ(c.trajectory.rotation_amplitude_rad, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(c.trajectory.rotation_frequency_hz, Eigen::Vector3d(0.4, 0.5, 0.6));
  EXPECT_EQ(c.trajectory.rotation_phase_rad, Eigen::Vector3d(0.7, 0.8, 0.9));
  EXPECT_EQ(c.trajectory.position_amplitude_m, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(c.trajectory.position_frequency_hz, Eigen::Vector3d(1.1, 1.2, 1.3));
  EXPECT_EQ(c.trajectory.position_phase_rad, Eigen::Vector3d(1.4, 1.5, 1.6));
  EXPECT_EQ(c.camera.distortion_model, "equidistant");
  EXPECT_EQ(c.camera.intrinsics, (std::vector<double>{190.97, 190.98, 254.93, 256.89}));
  EXPECT_EQ(c.camera.distortion_coeffs, (std::vector<double>{0.003, 0.0007, -0.002, 0.0002}));
  EXPECT_EQ(c.camera.width, 512);
  EXPECT_EQ(c.camera.height, 511);
  EXPECT_EQ(c.camchain_error.focal_scale, 1.002);
  EXPECT_EQ(c.camchain_error.principal_point_offset_px, Eigen::Vector2d(1.5, -2.0));
  EXPECT_EQ(c.camchain_error.distortion_delta, (std::vector<double>{0.001, 0, 0, 0}));
  EXPECT_EQ(c.target.type, VIC_TARGET_CHECKERBOARD);
  EXPECT_EQ(c.target.rows, 6);
  EXPECT_EQ(c.target.cols, 7);
  EXPECT_EQ(c.target.row_spacing, 0.06);
  EXPECT_EQ(c.target.col_spacing, 0.05);
  EXPECT_EQ(c.target_tilt_rad, -0.1);
  EXPECT_EQ(c.target_roll_rad, 3.14);
  Eigen::Matrix4d T;
  T << 0, -1, 0, 0.01, 1, 0, 0, 0.02, 0, 0, 1, 0.03, 0, 0, 0, 1;
  EXPECT_LT((c.T_cam_imu - T).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(c.imu_noise.gyroscope_noise_density, 1e-4);
  EXPECT_EQ(c.imu_noise.gyroscope_random_walk, 2e-5);
  EXPECT_EQ(c.imu_noise.accelerometer_noise_density, 3e-3);
  EXPECT_EQ(c.imu_noise.accelerometer_random_walk, 4e-3);
  EXPECT_EQ(c.imu_noise_scale, 2.0);
  EXPECT_EQ(c.bias_instability.gyro_sigma, 1e-3);
  EXPECT_EQ(c.bias_instability.gyro_correlation_time_s, 10.0);
  EXPECT_EQ(c.bias_instability.accel_sigma, 1e-2);
  EXPECT_EQ(c.bias_instability.accel_correlation_time_s, 20.0);
  EXPECT_EQ(c.gyro_bias, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(c.accel_bias, Eigen::Vector3d(-0.1, -0.2, -0.3));
  EXPECT_EQ(c.S_g(2, 1), 0.003);
  EXPECT_EQ(c.S_g(0, 1), 0.0);
  EXPECT_EQ(c.T_g(1, 1), 2e-3);
  EXPECT_EQ(c.S_a(0, 1), 0.001);
  EXPECT_EQ(c.S_a(2, 0), 0.003);
  EXPECT_EQ(c.pixel_noise_px, 0.2);
  EXPECT_EQ(c.outlier_fraction, 0.01);
  EXPECT_EQ(c.outlier_magnitude_px, 30.0);
  EXPECT_EQ(c.gravity, 9.80665);
  EXPECT_TRUE(c.noise_free);

  const SimConfig fixed = parse_sim_config("trajectory: {type: static}\nimu_rate_hz: 100\n", "sim.yaml");
  EXPECT_EQ(fixed.trajectory.type, TrajectoryType::kStatic);
  EXPECT_EQ(fixed.trajectory.standoff_m, 1.0);  // the map's other keys keep their defaults
  const SimConfig partial =
      parse_sim_config("target:\n  tagRows: 4\ncamera:\n  intrinsics: [400, 400, 376, 240]\n", "sim.yaml");
  EXPECT_EQ(partial.target.rows, 4);
  EXPECT_EQ(partial.target.cols, 6);
  EXPECT_EQ(partial.camera.distortion_coeffs.size(), 4u);
}

TEST(SimConfig, RotationWithinToleranceIsProjectedOntoSo3) {
  const SimConfig c = parse_sim_config(
      "T_cam_imu: [[1, 2e-7, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n", "sim.yaml");
  const Eigen::Matrix3d R = c.T_cam_imu.topLeftCorner<3, 3>();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(R(0, 1), 1e-7, 1e-12);
}

TEST(SimConfig, ErrorsNameTheFileTheLineAndTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"seed: 1\nbogus: 2\n", "sim.yaml:2: bogus: unknown key"},
      {"trajectory:\n  type: sinusoid\n  bogus: 1\n", "sim.yaml:3: trajectory.bogus: unknown key"},
      {"trajectory:\n  type: spiral\n", "sim.yaml:2: trajectory.type: expected sinusoid or static, got 'spiral'"},
      {"duration_s: ten\n", "sim.yaml:1: duration_s: expected a finite number, got 'ten'"},
      {"\nduration_s: -3\n", "sim.yaml:2: duration_s: must be positive, got -3"},
      {"seed: -1\n", "sim.yaml:1: seed: expected an integer in [0, 2^64), got '-1'"},
      {"seed: 1\nseed: 2\n", "sim.yaml:2: seed: duplicate key (first on line 1)"},
      {"noise_free: maybe\n", "sim.yaml:1: noise_free: expected true or false"},
      {"gyro_bias: [1, 2]\n", "sim.yaml:1: gyro_bias: expected 3 numbers, got 2"},
      {"S_g: [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]\n",
       "sim.yaml:1: S_g: must be lower triangular (S_g = K_g M_g, Nikolic 2016 eq. 10)"},
      {"S_a: [[1, 0, 0], [0, 1, 0]]\n", "sim.yaml:1: S_a: expected 3 rows of 3 numbers, got 2 rows"},
      {"outlier_fraction: 1.5\n", "sim.yaml:1: outlier_fraction: must be in [0, 1], got 1.5"},
      {"duration_s: 0.15\n",
       "sim.yaml:1: duration_s: too short for a camera frame (the IMU runs 0.1 s before the first exposure and "
       "after the last)"},
      {"camera_rate_hz: 20\nline_delay: 2e-4\n",
       "sim.yaml:2: line_delay: the readout |line_delay| x height must be shorter than the frame period"},
      {"imu_rate_hz: 100\nimu_noise:\n  update_rate: 200\n",
       "sim.yaml:3: imu_noise.update_rate: must equal imu_rate_hz (100)"},
      {"imu_noise:\n  gyroscope_noise_density: 0\n",
       "sim.yaml:2: imu_noise.gyroscope_noise_density: must be positive, got 0"},
      {"target:\n  target_type: checkerboard\n  targetRows: 6\n",
       "sim.yaml:1: target: a checkerboard needs 'targetCols'"},
      {"target:\n  target_type: checkerboard\n  tagSize: 0.1\n",
       "sim.yaml:3: target.tagSize: does not apply to a target of type checkerboard"},
      {"trajectory:\n  standoff_m: 2\n  rotation_amplitude_rad: [0.1, 2, 0.1]\n",
       "sim.yaml:3: trajectory.rotation_amplitude_rad: each amplitude must be at most 1.2 rad"},
      {"static_start_s: 1\ntrajectory:\n  ramp_s: 0\n",
       "sim.yaml:3: trajectory.ramp_s: must be positive after a static start (the motion would jump)"},
      {"T_cam_imu: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]\n",
       "sim.yaml:1: T_cam_imu[3]: the last row must be [0, 0, 0, 1]"},
      {"camchain_error:\n  distortion_delta: [0.1]\n",
       "sim.yaml:1: camchain_error: distortion_delta needs one value per distortion coefficient (4), got 1"},
      {"duration_s: [1, 2\n", "sim.yaml:2: YAML syntax error: end of sequence flow not found"},
      {"- 1\n- 2\n", "sim.yaml:1: expected a YAML mapping of keys to values"},
  };
  for (const auto& [text, message] : cases) EXPECT_EQ(parse_error(text), message) << text;

  // Camera problems name the camera entry's line and the model's reason.
  const std::string camera = parse_error("seed: 4\ncamera:\n  intrinsics: [1, 2, 3]\n");
  EXPECT_EQ(camera.rfind("sim.yaml:2: camera: ", 0), 0u) << camera;
}

TEST(SimConfig, ValidateRejectsProgrammaticConfigs) {
  SimConfig c;
  c.S_g(1, 2) = 0.01;
  try {
    validate_sim_config(c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT);
    EXPECT_EQ(std::string(e.what()), "S_g: must be lower triangular (S_g = K_g M_g, Nikolic 2016 eq. 10)");
  }
  SimConfig d;
  d.static_start_s = 25.0;
  EXPECT_THROW(validate_sim_config(d), Error);
  EXPECT_NO_THROW(validate_sim_config(SimConfig()));
}

}  // namespace
}  // namespace vic
