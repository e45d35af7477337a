#include "diagnose/noise_tests.hpp"

#include <algorithm>
#include <cmath>

#include "diagnose/distributions.hpp"
#include "estimate/camera_only.hpp"

namespace vic {
namespace {

constexpr double kGrossErrorSigmas = 10.0;

}  // namespace

EffectTest imu_noise_scale_test(const ImuNoiseLevel& level, double model_scale) {
  EffectTest t;
  t.effect = Effect::kImuNoiseScale;
  t.method = "white-noise-level";
  t.dof = 1;
  const double z = (level.pooled_ratio / (model_scale * model_scale) - 1.0) / level.pooled_ratio_sigma;
  t.statistic = z * z;
  t.p_value = chi_square_sf(t.statistic, 1.0);
  t.log_p_value = chi_square_log_sf(t.statistic, 1.0);
  const double s = std::sqrt(std::max(level.pooled_ratio, 0.0));
  t.estimate = Eigen::VectorXd::Constant(1, s);
  // Var[r_bar] = r_bar^2 35 / (54 N) at the estimate; d sqrt(r) = dr / (2 sqrt(r)).
  t.sigma = Eigen::VectorXd::Constant(1, 0.5 * s * level.pooled_ratio_sigma);
  return t;
}

EffectTest outlier_test(const CameraModel& camera, const std::vector<Frame>& frames, double sigma_px) {
  EffectTest t;
  t.effect = Effect::kOutliers;
  t.method = "outlier-count";
  t.dof = 1;
  CameraOnlyOptions options;
  options.outlier_sigmas = kGrossErrorSigmas;
  options.pixel_sigma_px = sigma_px;
  const CameraOnlyFit fit = fit_camera_only(camera, frames, options);
  long corners = 0;
  for (const Frame& f : frames) corners += static_cast<long>(f.observations.size());
  const double N = static_cast<double>(std::max(corners, 1L));
  const double c = kGrossErrorSigmas;
  const double lambda = N * std::exp(-0.5 * c * c);
  const long k = fit.removed_corners;
  const double kd = static_cast<double>(k);
  t.statistic = kd > lambda ? 2.0 * (kd * std::log(kd / lambda) - (kd - lambda)) : 0.0;
  t.p_value = poisson_sf(k, lambda);
  // Where P(X >= k) underflows, its leading term P(X = k) = lambda^k e^-lambda / k!.
  t.log_p_value = t.p_value > 1e-300 ? std::log(t.p_value) : kd * std::log(lambda) - lambda - std::lgamma(kd + 1.0);
  t.estimate = Eigen::VectorXd::Constant(1, kd / N);
  if (k > 0) t.sigma = Eigen::VectorXd::Constant(1, std::sqrt(kd) / N);
  return t;
}

}  // namespace vic
