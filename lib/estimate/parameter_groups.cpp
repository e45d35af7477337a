#include "estimate/parameter_groups.hpp"

namespace vic {

const char* param_group_name(ParamGroup g) {
  switch (g) {
    case ParamGroup::kExtrinsicRotation: return "extrinsic_rotation";
    case ParamGroup::kExtrinsicTranslation: return "extrinsic_translation";
    case ParamGroup::kGravityDirection: return "gravity_direction";
    case ParamGroup::kTimeshift: return "timeshift";
    case ParamGroup::kGyroScaleMisalignment: return "gyro_scale_misalignment";
    case ParamGroup::kGyroGSensitivity: return "gyro_g_sensitivity";
    case ParamGroup::kAccelScaleMisalignment: return "accel_scale_misalignment";
  }
  return "unknown";
}

}  // namespace vic
