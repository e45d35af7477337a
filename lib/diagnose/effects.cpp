#include "diagnose/effects.hpp"

#include <algorithm>

#include "models/imu_model.hpp"

namespace vic {
namespace {

constexpr const char* kEffectNames[kNumEffects] = {
    "timeshift",         "gyro_scale",       "gyro_misalignment", "gyro_g_sensitivity",
    "accel_scale",       "accel_misalignment", "rolling_shutter", "camera_intrinsics",
    "imu_noise_scale",   "bias_instability", "outliers"};

constexpr const char* kNoTimeshiftSuffix = "-no-timeshift";

}  // namespace

const char* effect_name(Effect e) { return kEffectNames[static_cast<int>(e)]; }

bool effect_from_name(const std::string& name, Effect* e) {
  for (int i = 0; i < kNumEffects; ++i) {
    if (name == kEffectNames[i]) {
      *e = static_cast<Effect>(i);
      return true;
    }
  }
  return false;
}

std::optional<ParamGroup> effect_group(Effect e) {
  switch (e) {
    case Effect::kTimeshift: return ParamGroup::kTimeshift;
    case Effect::kGyroScale: return ParamGroup::kGyroScale;
    case Effect::kGyroMisalignment: return ParamGroup::kGyroMisalignment;
    case Effect::kGyroGSensitivity: return ParamGroup::kGyroGSensitivity;
    case Effect::kAccelScale: return ParamGroup::kAccelScale;
    case Effect::kAccelMisalignment: return ParamGroup::kAccelMisalignment;
    case Effect::kRollingShutter: return ParamGroup::kLineDelay;
    case Effect::kCameraIntrinsics: return ParamGroup::kCameraIntrinsics;
    case Effect::kImuNoiseScale:
    case Effect::kBiasInstability:
    case Effect::kOutliers: return std::nullopt;
  }
  return std::nullopt;
}

bool DiagnosisModel::has(Effect e) const {
  return base_contains(e) || std::find(added.begin(), added.end(), e) != added.end();
}

bool DiagnosisModel::base_contains(Effect e) const {
  if (e == Effect::kTimeshift) return base_timeshift;
  const std::optional<ParamGroup> g = effect_group(e);
  return g && (imu_model_groups(imu_model) & param_group_bit(*g)) != 0;
}

unsigned DiagnosisModel::estimated_groups() const {
  unsigned groups = imu_model_groups(imu_model);
  if (base_timeshift) groups |= param_group_bit(ParamGroup::kTimeshift);
  for (Effect e : added) {
    if (const std::optional<ParamGroup> g = effect_group(e)) groups |= param_group_bit(*g);
  }
  return groups;
}

std::string DiagnosisModel::name() const {
  std::string s = imu_model_name(imu_model);
  if (!base_timeshift && !has(Effect::kTimeshift)) s += kNoTimeshiftSuffix;
  for (Effect e : added) s += std::string("+") + effect_name(e);
  return s;
}

bool diagnosis_model_from_name(const std::string& name, DiagnosisModel* model) {
  std::string preset = name;
  bool timeshift = true;
  const std::string suffix = kNoTimeshiftSuffix;
  if (preset.size() > suffix.size() && preset.compare(preset.size() - suffix.size(), suffix.size(), suffix) == 0) {
    preset.resize(preset.size() - suffix.size());
    timeshift = false;
  }
  vic_imu_model imu_model;
  if (!imu_model_from_name(preset, &imu_model)) return false;
  *model = DiagnosisModel();
  model->imu_model = imu_model;
  model->base_timeshift = timeshift;
  return true;
}

CalibrationOptions model_options(const DiagnosisModel& model, double pixel_sigma_px, const CalibrationResult* start) {
  CalibrationOptions o;
  o.imu_model = model.imu_model;
  const unsigned groups = model.estimated_groups();
  o.estimate_timeshift = (groups & param_group_bit(ParamGroup::kTimeshift)) != 0;
  o.extra_groups = groups & ~imu_model_groups(model.imu_model) & ~param_group_bit(ParamGroup::kTimeshift);
  o.pixel_sigma_px = pixel_sigma_px;
  if (model.has(Effect::kImuNoiseScale)) {
    o.imu_noise_scale = model.imu_noise_scale;
    o.bias_walk_scale = model.imu_noise_scale;
  }
  if (model.has(Effect::kBiasInstability)) o.bias_walk_scale *= model.bias_walk_scale;
  if (model.has(Effect::kOutliers)) o.robust_loss = CalibrationOptions::RobustLoss::kHuber;
  if (start != nullptr && !start->cameras.empty()) {
    o.initial_T_cam_imu = start->cameras[0].T_cam_imu;
    if (o.estimate_timeshift) o.initial_timeshift = start->cameras[0].timeshift_cam_imu;
    o.initial_imu = start->imu;
    if (start->cameras[0].line_delay) o.initial_line_delay = *start->cameras[0].line_delay;
  }
  return o;
}

}  // namespace vic
