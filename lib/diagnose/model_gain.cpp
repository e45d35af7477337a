#include "diagnose/model_gain.hpp"

#include <cmath>

#include "diagnose/model_fit.hpp"
#include "estimate/calibrate.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

struct ValidationFit {
  double normalized_cost = 0.0;
  double rms_px = 0.0;
  double visual_variance = 0.0;
  double inertial_variance = 0.0;
  double neg2_log_likelihood = 0.0;
  int frames = 0;
};

ValidationFit validate(const Dataset& validation, const DiagnosisModel& model, const CalibrationResult& fit) {
  Dataset data = validation;
  data.cameras[0].model = fit.cameras[0].camera;  // the refined intrinsics, when estimated
  CalibrationOptions o = model_options(model, fit.pixel_sigma_px, &fit);
  o.fixed_groups = kAllParamGroups & ~param_group_bit(ParamGroup::kGravityDirection);
  const CalibrationResult v = calibrate(data, VIC_BACKEND_BATCH_ML, o);
  const CostParts& c = v.cost_parts;
  ValidationFit out;
  out.normalized_cost = v.normalized_cost;
  out.rms_px = v.reprojection_rms_px;
  out.visual_variance = c.visual_rows > 0 ? c.visual / c.visual_rows : 0.0;
  const int inertial_rows = c.gyro_white_rows + c.accel_white_rows + c.gyro_bias_walk_rows + c.accel_bias_walk_rows;
  out.inertial_variance =
      inertial_rows > 0 ? (c.gyro_white + c.accel_white + c.gyro_bias_walk + c.accel_bias_walk) / inertial_rows : 0.0;
  out.frames = v.frames_used;
  const double cost = c.visual_robust + c.gyro_white + c.accel_white + c.gyro_bias_walk + c.accel_bias_walk;
  out.neg2_log_likelihood = cost + v.log_det_information + 2.0 * c.visual_rows * std::log(v.pixel_sigma_px) +
                            2.0 * (c.gyro_white_rows + c.accel_white_rows) * std::log(o.imu_noise_scale) +
                            2.0 * (c.gyro_bias_walk_rows + c.accel_bias_walk_rows) * std::log(o.bias_walk_scale);
  return out;
}

}  // namespace

ModelGain measure_gain(const Dataset& validation, const DiagnosisModel& base, const CalibrationResult& base_fit,
                       const DiagnosisModel& extended, const CalibrationResult& extended_fit) {
  const ValidationFit b = validate(validation, base, base_fit);
  const ValidationFit e = validate(validation, extended, extended_fit);
  ModelGain g;
  g.validation_cost_base = b.normalized_cost;
  g.validation_cost_extended = e.normalized_cost;
  g.validation_rms_px_base = b.rms_px;
  g.validation_rms_px_extended = e.rms_px;
  g.visual_variance_base = b.visual_variance;
  g.visual_variance_extended = e.visual_variance;
  g.inertial_variance_base = b.inertial_variance;
  g.inertial_variance_extended = e.inertial_variance;
  g.validation_frames = e.frames;
  g.validation_neg2_log_likelihood_base = b.neg2_log_likelihood;
  g.validation_neg2_log_likelihood_extended = e.neg2_log_likelihood;
  const Eigen::Matrix4d& Tb = base_fit.cameras[0].T_cam_imu;
  const Eigen::Matrix4d& Te = extended_fit.cameras[0].T_cam_imu;
  const Eigen::Matrix3d Rb = Tb.topLeftCorner<3, 3>(), Re = Te.topLeftCorner<3, 3>();
  g.rotation_change_rad = Log(Rb.transpose() * Re);
  // p_imu_cam = -R_cam_imu^T t_cam_imu (conventions).
  g.translation_change_m = -Re.transpose() * Te.topRightCorner<3, 1>() + Rb.transpose() * Tb.topRightCorner<3, 1>();
  g.sigma_rotation_rad = extended_fit.cameras[0].sigma_rotation_rad;
  g.sigma_translation_m = extended_fit.cameras[0].sigma_translation_m;
  return g;
}

}  // namespace vic
