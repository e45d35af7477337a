#include "diagnose/simulated_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/error.hpp"
#include "diagnose/distributions.hpp"
#include "diagnose/model_fit.hpp"
#include "math/so3.hpp"
#include "sim/random_stream.hpp"

namespace vic {
namespace {

// Cubic Hermite on [0, h] with values x0, x1 and derivatives d0, d1: x(s) = x0 + d0 s + c2 s^2 + c3 s^3.
struct Hermite {
  Eigen::Vector3d x0, d0, c2, c3;
  Hermite(const Eigen::Vector3d& x0_, const Eigen::Vector3d& d0_, const Eigen::Vector3d& x1,
          const Eigen::Vector3d& d1, double h)
      : x0(x0_), d0(d0_) {
    c2 = (3.0 * (x1 - x0) / h - 2.0 * d0 - d1) / h;
    c3 = (2.0 * (x0 - x1) / h + d0 + d1) / (h * h);
  }
  Eigen::Vector3d value(double s) const { return x0 + s * (d0 + s * (c2 + s * c3)); }
  Eigen::Vector3d rate(double s) const { return d0 + s * (2.0 * c2 + 3.0 * s * c3); }
  Eigen::Vector3d accel(double s) const { return 2.0 * c2 + 6.0 * s * c3; }
};

}  // namespace

double student_t_two_sided_p(double t, int dof) {
  if (dof < 1) throw Error(VIC_ERROR_INVALID_ARGUMENT, "student_t_two_sided_p: dof must be >= 1");
  const double theta = std::atan(std::abs(t) / std::sqrt(static_cast<double>(dof)));
  const double s = std::sin(theta), c = std::cos(theta);
  double a;  // P(|T| < |t|)
  if (dof % 2 == 1) {
    double sum = 0.0, term = c;
    for (int k = 1; k <= (dof - 1) / 2; ++k) {  // c + (2/3) c^3 + (2 4)/(3 5) c^5 + ... up to c^(dof-2)
      sum += term;
      term *= c * c * (2.0 * k) / (2.0 * k + 1.0);
    }
    a = 2.0 / M_PI * (theta + s * sum);
  } else {
    double sum = 0.0, term = 1.0;
    for (int k = 1; k <= dof / 2; ++k) {  // 1 + (1/2) c^2 + (1 3)/(2 4) c^4 + ... up to c^(dof-2)
      sum += term;
      term *= c * c * (2.0 * k - 1.0) / (2.0 * k);
    }
    a = s * sum;
  }
  return std::clamp(1.0 - a, 0.0, 1.0);
}

Dataset simulate_from_fit(const Dataset& dataset, const CalibrationResult& fit, double noise_scale, double walk_scale,
                          uint64_t seed) {
  if (!fit.details || fit.details->frames.size() < 2 || fit.cameras.empty() || !dataset.has_imu_noise) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "simulate_from_fit: the fit holds no residual details or no noise model");
  }
  const ResidualDetails& d = *fit.details;
  const std::vector<FrameStateEstimate>& x = d.frames;
  const int F = static_cast<int>(x.size());
  const int64_t t_ref = x.front().t_ns;
  const double shift = fit.cameras[0].timeshift_cam_imu;
  std::vector<double> t(F);
  for (int k = 0; k < F; ++k) t[k] = static_cast<double>(x[k].t_ns - t_ref) * 1e-9 + shift;

  // Angular rates at the states: the mean of the neighbouring intervals' mean rates.
  std::vector<Eigen::Vector3d> phi(F - 1), w(F);
  for (int k = 0; k + 1 < F; ++k) phi[k] = Log(x[k].R_W_B.transpose() * x[k + 1].R_W_B);
  for (int k = 0; k < F; ++k) {
    const Eigen::Vector3d before = k > 0 ? Eigen::Vector3d(phi[k - 1] / (t[k] - t[k - 1])) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d after = k + 1 < F ? Eigen::Vector3d(phi[k] / (t[k + 1] - t[k])) : Eigen::Vector3d::Zero();
    w[k] = k == 0 ? after : k + 1 == F ? before : Eigen::Vector3d(0.5 * (before + after));
  }
  std::vector<Hermite> pos, rot;
  pos.reserve(F - 1);
  rot.reserve(F - 1);
  for (int k = 0; k + 1 < F; ++k) {
    const double h = t[k + 1] - t[k];
    pos.emplace_back(x[k].p_W_B, x[k].v_W_B, x[k + 1].p_W_B, x[k + 1].v_W_B, h);
    rot.emplace_back(Eigen::Vector3d::Zero(), w[k], phi[k], Jr_inv(phi[k]) * w[k + 1], h);
  }
  const Eigen::Vector3d g_W = d.R_W_T * fit.gravity_target;

  std::vector<int64_t> dts(dataset.imu.size() - 1);
  for (size_t i = 1; i < dataset.imu.size(); ++i) dts[i - 1] = dataset.imu[i].t_ns - dataset.imu[i - 1].t_ns;
  std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
  const double rate_hz = 1e9 / static_cast<double>(dts[dts.size() / 2]);
  const double sigma_g = dataset.imu_noise.gyroscope_noise_density * noise_scale * std::sqrt(rate_hz);
  const double sigma_a = dataset.imu_noise.accelerometer_noise_density * noise_scale * std::sqrt(rate_hz);
  const double walk_g = dataset.imu_noise.gyroscope_random_walk * walk_scale;
  const double walk_a = dataset.imu_noise.accelerometer_random_walk * walk_scale;
  RandomStream gyro_noise(seed, SimStream::kGyroNoise), accel_noise(seed, SimStream::kAccelNoise);
  RandomStream gyro_walk(seed, SimStream::kGyroBiasWalk), accel_walk(seed, SimStream::kAccelBiasWalk);
  Eigen::Vector3d b_g = x.front().b_g, b_a = x.front().b_a;
  double t_prev = 0.0;
  bool first = true;
  RandomStream pixel_noise(seed, SimStream::kPixelNoise);

  Dataset out = dataset;
  out.root.clear();
  out.imu.clear();
  const double h_first = t[1] - t[0], h_last = t[F - 1] - t[F - 2];
  for (const ImuSample& m : dataset.imu) {
    const double ti = static_cast<double>(m.t_ns - t_ref) * 1e-9;
    if (ti < t[0] - h_first || ti > t[F - 1] + h_last) continue;  // beyond one interval of the states
    if (!first) {  // Nikolic 2016 eq. 9 (tau = infinity)
      const double sqrt_dt = std::sqrt(ti - t_prev);
      b_g += walk_g * sqrt_dt * Eigen::Vector3d(gyro_walk.normal(), gyro_walk.normal(), gyro_walk.normal());
      b_a += walk_a * sqrt_dt * Eigen::Vector3d(accel_walk.normal(), accel_walk.normal(), accel_walk.normal());
    }
    first = false;
    t_prev = ti;
    const int k = std::clamp(static_cast<int>(std::upper_bound(t.begin(), t.end(), ti) - t.begin()) - 1, 0, F - 2);
    const double s = ti - t[k];
    const Eigen::Vector3d phi_s = rot[k].value(s);
    const Eigen::Matrix3d R_W_B = x[k].R_W_B * Exp(phi_s);
    const Eigen::Vector3d w_B = Jr(phi_s) * rot[k].rate(s);
    const Eigen::Vector3d a_B = R_W_B.transpose() * (pos[k].accel(s) - g_W);
    ImuSample sample;
    sample.t_ns = m.t_ns;
    sample.gyro = fit.imu.gyro(w_B, a_B, b_g) +
                  sigma_g * Eigen::Vector3d(gyro_noise.normal(), gyro_noise.normal(), gyro_noise.normal());
    sample.accel = fit.imu.accel(a_B, b_a) +
                   sigma_a * Eigen::Vector3d(accel_noise.normal(), accel_noise.normal(), accel_noise.normal());
    out.imu.push_back(sample);
  }

  // The corners the fit kept, at its predictions plus fresh noise; their target points from the data.
  std::map<int32_t, Eigen::Vector3d> p_T;
  for (const Frame& f : dataset.cameras[0].frames) {
    for (const Observation& o : f.observations) p_T.emplace(o.point_id, o.p_T);
  }
  const double sigma_px = fit.pixel_sigma_px;
  std::vector<Frame> frames(F);
  for (int k = 0; k < F; ++k) frames[k].t_ns = x[k].t_ns;
  for (const CornerResidual& c : d.corners) {
    Observation o;
    o.point_id = c.point_id;
    o.p_T = p_T.at(c.point_id);
    const double nu = pixel_noise.normal(), nv = pixel_noise.normal();
    o.uv = Eigen::Vector2d(c.u + sigma_px * (c.du + nu), c.v + sigma_px * (c.dv + nv));
    frames[c.frame].observations.push_back(o);
  }
  frames.erase(std::remove_if(frames.begin(), frames.end(), [](const Frame& f) { return f.observations.empty(); }),
               frames.end());
  out.cameras.resize(1);
  out.cameras[0].frames = std::move(frames);
  out.cameras[0].images.clear();
  return out;
}

SimulationComparison compare_with_simulation(const Dataset& dataset, const DiagnosisModel& model,
                                             const CalibrationResult& fit, int replicas, double family_alpha,
                                             uint64_t seed) {
  if (replicas < 2) throw Error(VIC_ERROR_INVALID_ARGUMENT, "compare_with_simulation: at least 2 replicas");
  SimulationComparison out;
  out.replicas = replicas;
  out.family_alpha = family_alpha;
  out.measured = residual_statistics(dataset, fit);
  const CalibrationOptions o = model_options(model, fit.pixel_sigma_px, nullptr);
  ModelFitRequest request;
  request.residual_details = true;
  for (int r = 0; r < replicas; ++r) {
    const Dataset replica =
        simulate_from_fit(dataset, fit, o.imu_noise_scale, o.bias_walk_scale, seed + static_cast<uint64_t>(r));
    out.simulated.push_back(residual_statistics(replica, fit_model(replica, model, request)));
  }

  const auto measured = scalar_statistics(out.measured);
  std::vector<std::vector<std::pair<std::string, double>>> sims;
  for (const ResidualStatistics& s : out.simulated) sims.push_back(scalar_statistics(s));
  std::vector<double> p;
  const double R = replicas;
  for (size_t i = 0; i < measured.size(); ++i) {
    StatisticComparison c;
    c.name = measured[i].first;
    c.measured = measured[i].second;
    double mean = 0.0;
    for (const auto& s : sims) mean += s[i].second;
    mean /= R;
    double var = 0.0;
    for (const auto& s : sims) var += (s[i].second - mean) * (s[i].second - mean);
    c.simulated_mean = mean;
    c.simulated_sigma = std::sqrt(var / (R - 1.0));
    const double scale = c.simulated_sigma * std::sqrt(1.0 + 1.0 / R);
    c.z = scale > 0.0 ? (c.measured - mean) / scale : 0.0;
    c.p_value = scale > 0.0 ? student_t_two_sided_p(c.z, replicas - 1) : 1.0;
    p.push_back(c.p_value);
    out.statistics.push_back(c);
  }
  const std::vector<double> adjusted = holm_adjusted_p_values(p);
  for (size_t i = 0; i < out.statistics.size(); ++i) {
    out.statistics[i].p_adjusted = adjusted[i];
    out.statistics[i].significant = adjusted[i] <= family_alpha;
    if (out.statistics[i].significant) out.consistent = false;
  }
  return out;
}

}  // namespace vic
