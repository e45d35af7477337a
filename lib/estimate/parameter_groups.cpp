#include "estimate/parameter_groups.hpp"

#include <cstring>

namespace vic {

void imu_group_entry(ParamGroup g, int i, int* row, int* col) {
  static constexpr int kMisRow[3] = {1, 2, 2}, kMisCol[3] = {0, 0, 1};
  static constexpr int kOffRow[6] = {0, 0, 1, 1, 2, 2}, kOffCol[6] = {1, 2, 0, 2, 0, 1};
  switch (g) {
    case ParamGroup::kGyroScale:
    case ParamGroup::kAccelScale:
      *row = *col = i;
      return;
    case ParamGroup::kGyroMisalignment:
      *row = kMisRow[i];
      *col = kMisCol[i];
      return;
    case ParamGroup::kAccelMisalignment:
      *row = kOffRow[i];
      *col = kOffCol[i];
      return;
    default:
      *row = *col = -1;
  }
}

const char* param_group_name(ParamGroup g) {
  switch (g) {
    case ParamGroup::kExtrinsicRotation: return "extrinsic_rotation";
    case ParamGroup::kExtrinsicTranslation: return "extrinsic_translation";
    case ParamGroup::kGravityDirection: return "gravity_direction";
    case ParamGroup::kTimeshift: return "timeshift";
    case ParamGroup::kGyroScale: return "gyro_scale";
    case ParamGroup::kGyroMisalignment: return "gyro_misalignment";
    case ParamGroup::kGyroGSensitivity: return "gyro_g_sensitivity";
    case ParamGroup::kAccelScale: return "accel_scale";
    case ParamGroup::kAccelMisalignment: return "accel_misalignment";
    case ParamGroup::kLineDelay: return "line_delay";
    case ParamGroup::kCameraIntrinsics: return "camera_intrinsics";
  }
  return "unknown";
}

bool param_group_from_name(const char* name, ParamGroup* g) {
  if (name == nullptr) return false;
  for (int i = 0; i < kNumParamGroups; ++i) {
    if (std::strcmp(name, param_group_name(static_cast<ParamGroup>(i))) == 0) {
      *g = static_cast<ParamGroup>(i);
      return true;
    }
  }
  return false;
}

}  // namespace vic
