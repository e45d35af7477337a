#include "estimate/noise_identification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "common/error.hpp"
#include "estimate/allan.hpp"
#include "estimate/noise_local_level.hpp"
#include "estimate/noise_static_check.hpp"

namespace vic {
namespace {

constexpr size_t kMinSamples = 1000;
constexpr double kMinDuration_s = 10.0;
constexpr double kGravity = 9.81;         // conventions: g
constexpr double kGravityTolerance = 0.2;  // mean accel norm within [0.8, 1.2] g
constexpr int kTausPerDecade = 10;
constexpr double kConfidence = 0.95;
constexpr double kZ95 = 1.959963984540054;  // standard normal 0.975 quantile
// The random walk counts as identified when its 95 % interval lies within a factor 1.5 of the
// estimate; the advice on the recording's length aims at a factor 1.2 (+-20 %).
constexpr double kIdentifiedFactor = 1.5;
constexpr double kTargetFactor = 1.2;
constexpr double kPi = 3.14159265358979323846;
constexpr double kWarnMinEdf = 30.0;
// A left-out term "dominates" when it is 3 times the white + random-walk model: on simulated white
// + random-walk records the four-term fit's spurious terms stay below ~1.2 times (180 axes).
constexpr double kDominates = 3.0;

std::string printf_string(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string printf_string(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof(buffer), fmt, args);
  va_end(args);
  return buffer;
}

std::string duration_text(double s) {
  if (s < 120.0) return printf_string("%.0f s", s);
  if (s < 7200.0) return printf_string("%.0f min", s / 60.0);
  return printf_string("%.1f h", s / 3600.0);
}

const char* key_name(int triad, bool random_walk) {
  if (triad == 0) return random_walk ? "gyroscope_random_walk" : "gyroscope_noise_density";
  return random_walk ? "accelerometer_random_walk" : "accelerometer_noise_density";
}

// One axis: Allan variance, four-term fit, ML refinement, the curve's intervals.
NoiseAxisEstimate estimate_axis(const std::vector<double>& y, int channel,
                                const std::vector<int64_t>& m, const std::vector<double>& tau,
                                const std::vector<AllanEdfTerms>& edf_terms, double tau0,
                                std::vector<double>& theta, const std::string& source) {
  const size_t n = y.size();
  NoiseAxisEstimate e;
  double sum = 0.0;
  for (double v : y) sum += v;
  e.mean = sum / static_cast<double>(n);

  std::vector<double> avar(m.size());
  overlapping_allan_variance(y.data(), n, m, theta, avar.data());
  for (size_t i = 0; i < avar.size(); ++i) {
    if (!(avar[i] > 0.0)) {
      throw_bad_input(source, 0,
                      std::string(channel_name(channel)) +
                          printf_string(" has a zero Allan variance at tau = %g s: its values are "
                                        "quantised too coarsely for its noise to be identified",
                                        tau[i]));
    }
  }
  e.allan = fit_allan_noise_model(tau, avar, edf_terms, tau0);

  const double lambda_start = e.allan.K > 0.0 && e.allan.N > 0.0
                                  ? (e.allan.K * tau0 / e.allan.N) * (e.allan.K * tau0 / e.allan.N)
                                  : 1.0 / static_cast<double>(n);
  const LocalLevelFit ml = fit_local_level(y.data(), n, lambda_start);
  if (!ml.converged) {
    throw Error(VIC_ERROR_DIVERGED,
                location_prefix(source, 0) + "the maximum-likelihood noise fit of " +
                    channel_name(channel) +
                    " found no maximum: its white noise and random walk cannot be separated");
  }
  // r = N^2 rate, q = K^2 / rate (conventions).
  e.noise_density = std::sqrt(ml.r * tau0);
  e.random_walk = std::sqrt(ml.q / tau0);
  e.random_walk_resolved = ml.q_resolved;
  const double sd_log_N = 0.5 * std::sqrt(ml.covariance_log(0, 0));
  e.noise_density_ci95[0] = e.noise_density * std::exp(-kZ95 * sd_log_N);
  e.noise_density_ci95[1] = e.noise_density * std::exp(kZ95 * sd_log_N);
  if (ml.q_resolved) {
    const double sd_log_K = 0.5 * std::sqrt(ml.covariance_log(1, 1));
    e.random_walk_ci95[0] = e.random_walk * std::exp(-kZ95 * sd_log_K);
    e.random_walk_ci95[1] = e.random_walk * std::exp(kZ95 * sd_log_K);
  } else {
    e.random_walk_ci95[0] = 0.0;
    e.random_walk_ci95[1] = std::sqrt(ml.q_upper95 / tau0);
  }

  const size_t count = m.size();
  e.adev.resize(count);
  e.adev_ci95_low.resize(count);
  e.adev_ci95_high.resize(count);
  e.edf.resize(count);
  e.fit_adev.resize(count);
  e.model_adev.resize(count);
  const double N2 = e.noise_density * e.noise_density, K2 = e.random_walk * e.random_walk;
  for (size_t i = 0; i < count; ++i) {
    e.edf[i] = allan_edf(edf_terms[i], ml.r, ml.q);
    double low = 0.0, high = 0.0;
    allan_variance_interval(avar[i], e.edf[i], kConfidence, &low, &high);
    e.adev[i] = std::sqrt(avar[i]);
    e.adev_ci95_low[i] = std::sqrt(low);
    e.adev_ci95_high[i] = std::sqrt(high);
    e.fit_adev[i] = std::sqrt(e.allan.avar(tau[i]));
    e.model_adev[i] = std::sqrt(N2 / tau[i] + K2 * tau[i] / 3.0);
  }
  return e;
}

// The random walk's key value of an axis: the estimate, or the upper bound when unresolved.
double random_walk_key(const NoiseAxisEstimate& a) {
  return a.random_walk_resolved ? a.random_walk : a.random_walk_ci95[1];
}

void choose_worst_axes(NoiseTriadEstimate& t) {
  for (int i = 1; i < 3; ++i) {
    if (t.axes[i].noise_density > t.axes[t.worst_noise_density_axis].noise_density) {
      t.worst_noise_density_axis = i;
    }
    if (random_walk_key(t.axes[i]) > random_walk_key(t.axes[t.worst_random_walk_axis])) {
      t.worst_random_walk_axis = i;
    }
  }
}

// Is the recording long enough for the random walk of the key's axis?
void warn_random_walk(const NoiseTriadEstimate& t, int triad, double duration_s,
                      std::vector<std::string>& warnings) {
  const NoiseAxisEstimate& a = t.axes[t.worst_random_walk_axis];
  const std::string axis = channel_name(3 * triad + t.worst_random_walk_axis);
  const double log_target = std::log(kTargetFactor);
  if (!a.random_walk_resolved) {
    // For T >> the white/random-walk crossover, sd(log K) ~ 2 sqrt(N / (K T)) (the Whittle
    // information of the local-level model, n sqrt(lambda) / 16 for log lambda): the upper bound
    // K gives the shortest length that could reach the target.
    const double sd_target = log_target / kZ95;
    const double needed_s = 4.0 * a.noise_density / (a.random_walk_ci95[1] * sd_target * sd_target);
    warnings.push_back(printf_string(
        "%s: this %s recording cannot tell the bias random walk of %s from zero; the key holds its "
        "95 %% upper bound %.3g; at least %s at rest would identify it to +-20 %%",
        key_name(triad, true), duration_text(duration_s).c_str(), axis.c_str(),
        a.random_walk_ci95[1], duration_text(std::max(needed_s, duration_s)).c_str()));
    return;
  }
  const double factor = std::sqrt(a.random_walk_ci95[1] / a.random_walk_ci95[0]);
  if (factor <= kIdentifiedFactor) return;
  // sd(log K) scales as 1 / sqrt(T).
  const double ratio = std::log(factor) / log_target;
  warnings.push_back(printf_string(
      "%s: this %s recording identifies the bias random walk of %s only within a factor %.2f "
      "(95 %%); about %s at rest would identify it to +-20 %%",
      key_name(triad, true), duration_text(duration_s).c_str(), axis.c_str(), factor,
      duration_text(duration_s * ratio * ratio).c_str()));
}

// Terms of the four-term fit that the white + random-walk model of calibration leaves out, where
// they dominate the well-determined part of the curve (edf >= 30: the Allan variance known to
// +-50 % at 95 %); beyond it a single high estimate can pull the fit's ramp or floor up.
void warn_unmodelled(const NoiseAxisEstimate& a, int channel, const std::vector<double>& tau,
                     std::vector<std::string>& warnings) {
  size_t last = 0;
  while (last + 1 < tau.size() && a.edf[last + 1] >= kWarnMinEdf) ++last;
  const double tau_max = tau[last];
  const AllanNoiseModel& fit = a.allan;
  const char* unit = channel_unit(channel);
  if (fit.B > 0.0) {
    // Compare at the minimum of the white + random-walk part, tau* = sqrt(3) N / K.
    const double tau_star = fit.K > 0.0 ? std::min(std::sqrt(3.0) * fit.N / fit.K, tau_max) : tau_max;
    const double flicker = 2.0 * std::log(2.0) / kPi * fit.B * fit.B;
    const double ratio = flicker / fit.avar_white_walk(tau_star);
    if (ratio > kDominates) {
      warnings.push_back(printf_string(
          "%s: its bias instability (B = %.3g %s) dominates the Allan deviation near tau = %.3g s "
          "(%.1f times the white noise + random walk there); the white-noise + random-walk model "
          "that calibration uses leaves it out, so the random walk absorbs part of it",
          channel_name(channel), fit.B, unit, tau_star, ratio));
    }
  }
  if (fit.R > 0.0) {
    const double ramp = 0.5 * fit.R * fit.R * tau_max * tau_max;
    const double ratio = ramp / fit.avar_white_walk(tau_max);
    if (ratio > kDominates) {
      warnings.push_back(printf_string(
          "%s: a rate ramp (drift, R = %.3g %s/s; temperature?) dominates the Allan deviation at "
          "tau = %.3g s (%.1f times the white noise + random walk there); the random walk absorbs "
          "part of it",
          channel_name(channel), fit.R, unit, tau_max, ratio));
    }
  }
}

}  // namespace

NoiseIdentification identify_imu_noise(const std::vector<ImuSample>& imu, const std::string& source) {
  const size_t n = imu.size();
  if (n < 2) {
    throw_bad_input(source, 0,
                    printf_string("the recording is too short: %zu samples; vic noise needs at "
                                  "least %.0f s and %zu samples at rest",
                                  n, kMinDuration_s, kMinSamples));
  }
  const SamplingSummary sampling = summarize_sampling(imu, source);
  if (n < kMinSamples || sampling.duration_s < kMinDuration_s) {
    throw_bad_input(source, 0,
                    printf_string("the recording is too short: %.3f s, %zu samples; vic noise "
                                  "needs at least %.0f s and %zu samples at rest (the bias random "
                                  "walk needs minutes to hours)",
                                  sampling.duration_s, n, kMinDuration_s, kMinSamples));
  }

  std::array<std::vector<double>, 6> channels;
  for (int c = 0; c < 6; ++c) channels[c].resize(n);
  for (size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      channels[i][k] = imu[k].gyro[i];
      channels[3 + i][k] = imu[k].accel[i];
    }
    for (int c = 0; c < 6; ++c) {
      if (!std::isfinite(channels[c][k])) {
        throw_bad_input(source, 0,
                        printf_string("IMU sample %zu (t = %lld ns): %s is not finite", k,
                                      static_cast<long long>(imu[k].t_ns), channel_name(c)));
      }
    }
  }
  for (int c = 0; c < 6; ++c) {
    const std::vector<double>& y = channels[c];
    if (std::all_of(y.begin(), y.end(), [&](double v) { return v == y[0]; })) {
      throw_bad_input(source, 0,
                      std::string(channel_name(c)) +
                          " is constant over the whole recording: a dead or saturated sensor "
                          "has no noise to identify");
    }
  }

  const MotionCheck motion = check_static(channels, sampling.rate_hz);
  if (motion.moved) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE, location_prefix(source, 0) +
                                              "the recording is not static: " + motion.description +
                                              "; vic noise needs the unit at rest");
  }
  Eigen::Vector3d mean_accel = Eigen::Vector3d::Zero();
  for (const ImuSample& s : imu) mean_accel += s.accel;
  mean_accel /= static_cast<double>(n);
  if (std::abs(mean_accel.norm() - kGravity) > kGravityTolerance * kGravity) {
    throw_bad_input(source, 0,
                    printf_string("the mean accelerometer norm is %.3g m/s^2, far from g = %.2f "
                                  "m/s^2: vic noise needs accelerations in m/s^2 of a unit at rest",
                                  mean_accel.norm(), kGravity));
  }

  NoiseIdentification result;
  result.samples = n;
  result.duration_s = sampling.duration_s;
  result.source = source;
  const double tau0 = 1.0 / sampling.rate_hz;
  const std::vector<int64_t> m = allan_cluster_sizes(n, kTausPerDecade);
  std::vector<AllanEdfTerms> edf_terms(m.size());
  result.tau_s.resize(m.size());
  for (size_t i = 0; i < m.size(); ++i) {
    result.tau_s[i] = static_cast<double>(m[i]) * tau0;
    edf_terms[i] = allan_edf_terms(n, m[i]);
  }
  std::vector<double> theta;
  NoiseTriadEstimate* triads[2] = {&result.gyro, &result.accel};
  for (int c = 0; c < 6; ++c) {
    triads[c / 3]->axes[c % 3] =
        estimate_axis(channels[c], c, m, result.tau_s, edf_terms, tau0, theta, source);
  }
  for (NoiseTriadEstimate* t : triads) choose_worst_axes(*t);

  const NoiseTriadEstimate& g = result.gyro;
  const NoiseTriadEstimate& a = result.accel;
  result.kalibr.gyroscope_noise_density = g.axes[g.worst_noise_density_axis].noise_density;
  result.kalibr.gyroscope_random_walk = random_walk_key(g.axes[g.worst_random_walk_axis]);
  result.kalibr.accelerometer_noise_density = a.axes[a.worst_noise_density_axis].noise_density;
  result.kalibr.accelerometer_random_walk = random_walk_key(a.axes[a.worst_random_walk_axis]);
  result.kalibr.update_rate = sampling.rate_hz;
  result.gyroscope_random_walk_is_bound = !g.axes[g.worst_random_walk_axis].random_walk_resolved;
  result.accelerometer_random_walk_is_bound = !a.axes[a.worst_random_walk_axis].random_walk_resolved;

  if (sampling.gaps > 0) {
    result.warnings.push_back(printf_string(
        "%zu gaps in the time stamps lack %zu samples (the longest %.3f s at t = %.1f s after the "
        "start); the samples were treated as contiguous",
        sampling.gaps, sampling.missing_samples, sampling.longest_gap_s, sampling.longest_gap_at_s));
  }
  if (motion.disturbed) result.warnings.push_back(motion.description);
  for (int t = 0; t < 2; ++t) warn_random_walk(*triads[t], t, result.duration_s, result.warnings);
  for (int c = 0; c < 6; ++c) {
    warn_unmodelled(triads[c / 3]->axes[c % 3], c, result.tau_s, result.warnings);
  }
  return result;
}

}  // namespace vic
