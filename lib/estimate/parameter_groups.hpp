// The calibration parameters in groups (Nikolic 2016 Table I, "Parameters (fixed)"), in the order of
// the batch estimator's full parameter vector. Each group can be estimated or held fixed, and the
// observability check reports on each.
//
//   group                     dim  components (perturbation)
//   extrinsic_rotation         3   d in R_cam_imu = R^_cam_imu Exp(d)                      [rad]
//   extrinsic_translation      3   p_imu_cam (the camera's position in the IMU frame)       [m]
//   gravity_direction          2   the target's tilt: g_T = R_T_W Exp((d_x, d_y, 0)) g_W    [rad]
//   timeshift                  1   timeshift_cam_imu                                        [s]
//   gyro_scale_misalignment    6   S_g lower triangle (0,0) (1,0) (1,1) (2,0) (2,1) (2,2)   [-]
//   gyro_g_sensitivity         9   T_g row-major                                [rad/s / (m/s^2)]
//   accel_scale_misalignment   9   S_a row-major                                            [-]
#pragma once

namespace vic {

enum class ParamGroup : int {
  kExtrinsicRotation = 0,
  kExtrinsicTranslation = 1,
  kGravityDirection = 2,
  kTimeshift = 3,
  kGyroScaleMisalignment = 4,
  kGyroGSensitivity = 5,
  kAccelScaleMisalignment = 6,
};
constexpr int kNumParamGroups = 7;
constexpr int kFullParamDim = 33;

constexpr int kParamGroupDim[kNumParamGroups] = {3, 3, 2, 1, 6, 9, 9};
constexpr int kParamGroupOffset[kNumParamGroups] = {0, 3, 6, 8, 9, 15, 24};

// Bit of a group in CalibrationOptions::fixed_groups.
constexpr unsigned param_group_bit(ParamGroup g) { return 1u << static_cast<int>(g); }
constexpr int param_group_dim(ParamGroup g) { return kParamGroupDim[static_cast<int>(g)]; }
constexpr int param_group_offset(ParamGroup g) { return kParamGroupOffset[static_cast<int>(g)]; }

// "extrinsic_rotation", ... as in the list above.
const char* param_group_name(ParamGroup g);

}  // namespace vic
