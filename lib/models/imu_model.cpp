#include "models/imu_model.hpp"

namespace vic {

const char* imu_model_name(vic_imu_model model) {
  switch (model) {
    case VIC_IMU_CALIBRATED: return "calibrated";
    case VIC_IMU_SCALE_MISALIGNMENT: return "scale-misalignment";
    case VIC_IMU_SCALE_MISALIGNMENT_GSENS: return "scale-misalignment-gsens";
  }
  return nullptr;
}

bool imu_model_from_name(const std::string& name, vic_imu_model* model) {
  for (const vic_imu_model m : {VIC_IMU_CALIBRATED, VIC_IMU_SCALE_MISALIGNMENT, VIC_IMU_SCALE_MISALIGNMENT_GSENS}) {
    if (name == imu_model_name(m)) {
      *model = m;
      return true;
    }
  }
  return false;
}

}  // namespace vic
