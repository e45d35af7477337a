// The calibration parameters in groups (Nikolic 2016 Table I, "Parameters (fixed)", with the
// extensions the diagnosis may call for), in the order of the batch estimator's full parameter
// vector. Each group can be estimated or held fixed, the observability check reports on each, and
// every group the fit holds fixed gets a score test (result.hpp ScoreTest). The names are the
// JSON / C ABI names: snake_case and stable.
//
//   group                 dim  components (perturbation)                                      unit
//   extrinsic_rotation     3   d in R_cam_imu = R^_cam_imu Exp(d)                             rad
//   extrinsic_translation  3   p_imu_cam (the camera's position in the IMU frame)             m
//   gravity_direction      2   the target's tilt: g_T = R_T_W Exp((d_x, d_y, 0)) g_W          rad
//   timeshift              1   timeshift_cam_imu                                              s
//   gyro_scale             3   S_g diagonal (0,0) (1,1) (2,2)                                 -
//   gyro_misalignment      3   S_g strict lower triangle (1,0) (2,0) (2,1)                    -
//   gyro_g_sensitivity     9   T_g row-major                                    rad/s per m/s^2
//   accel_scale            3   S_a diagonal (0,0) (1,1) (2,2)                                 -
//   accel_misalignment     6   S_a off-diagonal (0,1) (0,2) (1,0) (1,2) (2,0) (2,1)           -
//   line_delay             1   rolling shutter: row v is exposed at t_stamp + (v - H/2) line_delay
//                              (conventions.md; H = image height)                         s/row
//   camera_intrinsics      n   the camera model's parameter vector (models/camera.hpp: its
//                              projection parameters then its distortion coefficients; n =
//                              CameraModel::num_params()), additive                  px and -
//
// camera_intrinsics comes last: its dimension depends on the camera model, the other offsets do not
// (kFixedParamDim). The IMU model presets map onto groups (imu_model_groups): calibrated = none,
// scale-misalignment = the four scale and misalignment groups (the full S_g and S_a),
// scale-misalignment-gsens = those and gyro_g_sensitivity.
#pragma once

#include "vic/vic.h"

namespace vic {

enum class ParamGroup : int {
  kExtrinsicRotation = 0,
  kExtrinsicTranslation = 1,
  kGravityDirection = 2,
  kTimeshift = 3,
  kGyroScale = 4,
  kGyroMisalignment = 5,
  kGyroGSensitivity = 6,
  kAccelScale = 7,
  kAccelMisalignment = 8,
  kLineDelay = 9,
  kCameraIntrinsics = 10,
};
constexpr int kNumParamGroups = 11;
// Dimension of every group but camera_intrinsics, which starts at this offset.
constexpr int kFixedParamDim = 34;

// camera_intrinsics' dimension is the camera's (0 here; ParamLayout has the real one).
constexpr int kParamGroupDim[kNumParamGroups] = {3, 3, 2, 1, 3, 3, 9, 3, 6, 1, 0};
constexpr int kParamGroupOffset[kNumParamGroups] = {0, 3, 6, 8, 9, 12, 15, 24, 27, 33, 34};

// Bit of a group in CalibrationOptions::fixed_groups / extra_groups.
constexpr unsigned param_group_bit(ParamGroup g) { return 1u << static_cast<int>(g); }
constexpr unsigned kAllParamGroups = (1u << kNumParamGroups) - 1u;
constexpr int param_group_offset(ParamGroup g) { return kParamGroupOffset[static_cast<int>(g)]; }

// The groups of an IMU model preset (no time shift, no extrinsics).
constexpr unsigned imu_model_groups(vic_imu_model model) {
  const unsigned sm = param_group_bit(ParamGroup::kGyroScale) | param_group_bit(ParamGroup::kGyroMisalignment) |
                      param_group_bit(ParamGroup::kAccelScale) | param_group_bit(ParamGroup::kAccelMisalignment);
  return model == VIC_IMU_SCALE_MISALIGNMENT         ? sm
         : model == VIC_IMU_SCALE_MISALIGNMENT_GSENS ? sm | param_group_bit(ParamGroup::kGyroGSensitivity)
                                                     : 0u;
}
constexpr unsigned kImuIntrinsicGroups = imu_model_groups(VIC_IMU_SCALE_MISALIGNMENT_GSENS);
// Groups the visual error terms depend on (the others enter through the inertial terms).
constexpr unsigned kVisualGroups = param_group_bit(ParamGroup::kExtrinsicRotation) |
                                   param_group_bit(ParamGroup::kExtrinsicTranslation) |
                                   param_group_bit(ParamGroup::kLineDelay) |
                                   param_group_bit(ParamGroup::kCameraIntrinsics);

// The full parameter vector's layout for a camera with num_camera_params parameters.
struct ParamLayout {
  explicit ParamLayout(int num_camera_params) : camera_dim(num_camera_params) {}
  int camera_dim;
  int full_dim() const { return kFixedParamDim + camera_dim; }
  int dim(ParamGroup g) const { return g == ParamGroup::kCameraIntrinsics ? camera_dim : kParamGroupDim[static_cast<int>(g)]; }
  int offset(ParamGroup g) const { return kParamGroupOffset[static_cast<int>(g)]; }
  // The group of full-vector index f (0 <= f < full_dim()).
  ParamGroup group_of(int f) const {
    int g = 0;
    while (g + 1 < kNumParamGroups && f >= kParamGroupOffset[g + 1]) ++g;
    return static_cast<ParamGroup>(g);
  }
};

// The (row, col) in S_g / S_a of component i of gyro_scale, gyro_misalignment, accel_scale or
// accel_misalignment (the orders in the table above).
void imu_group_entry(ParamGroup g, int i, int* row, int* col);

// "extrinsic_rotation", ... as in the table above.
const char* param_group_name(ParamGroup g);
// The inverse; returns false for an unknown name.
bool param_group_from_name(const char* name, ParamGroup* g);

}  // namespace vic
