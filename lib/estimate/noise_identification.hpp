// IMU noise identification from a static recording (`vic noise`): per axis, the overlapping Allan
// deviation with confidence intervals, a weighted least-squares fit of the four-term model on it
// (white noise, bias random walk, bias instability, rate ramp), and a maximum-likelihood
// refinement of white noise and random walk on the raw samples. Nikolic 2016 Sec. V-B identifies
// these parameters automatically by maximum likelihood from data at rest, and gives calibration the
// worst axis of each triad; Kalibr's imu.yaml keys here are that worst axis too.
//
// Pipeline (noise_*.hpp): sampling and motion checks -> Allan variance on a log grid of cluster
// sizes (10 per decade) -> four-term fit -> local-level ML, started from the fit -> the Allan
// curve's 95 % intervals from the edf of the ML white + random-walk model.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "estimate/noise_allan_fit.hpp"
#include "models/dataset.hpp"
#include "models/imu_model.hpp"

namespace vic {

// One axis. Units (u = rad/s for the gyro, m/s^2 for the accel): densities u/sqrt(Hz), random
// walks u/s/sqrt(Hz), bias instability u, rate ramp u/s.
struct NoiseAxisEstimate {
  double mean = 0.0;  // sample mean (bias, plus gravity's share on an accel axis)
  // Maximum likelihood on the raw samples, with 95 % intervals (Wald, in log space, from the
  // observed information).
  double noise_density = 0.0;
  double noise_density_ci95[2] = {0.0, 0.0};
  // When the record cannot tell the random walk from zero: random_walk = 0, random_walk_resolved
  // false and random_walk_ci95 = [0, the profile-likelihood upper bound].
  double random_walk = 0.0;
  double random_walk_ci95[2] = {0.0, 0.0};
  bool random_walk_resolved = true;
  // The four-term weighted least-squares fit on the Allan variance.
  AllanNoiseModel allan;
  // Allan deviation per tau (NoiseIdentification::tau_s): the estimate, its 95 % interval, its edf,
  // the four-term fit and the ML white + random-walk model (the one calibration uses).
  std::vector<double> adev, adev_ci95_low, adev_ci95_high, edf, fit_adev, model_adev;
};

struct NoiseTriadEstimate {
  std::array<NoiseAxisEstimate, 3> axes;
  int worst_noise_density_axis = 0;  // 0 x, 1 y, 2 z
  int worst_random_walk_axis = 0;    // by random_walk, or the upper bound of an unresolved axis
};

struct NoiseIdentification {
  ImuNoise kalibr;  // the worst axis of each triad; update_rate = the measured sample rate
  // True when the key is the upper bound of an unresolved random walk (see warnings).
  bool gyroscope_random_walk_is_bound = false;
  bool accelerometer_random_walk_is_bound = false;
  NoiseTriadEstimate gyro, accel;
  std::vector<double> tau_s;
  size_t samples = 0;
  double duration_s = 0.0;
  std::string source;
  std::vector<std::string> warnings;  // one line each
};

// Identifies the noise of a static recording. `source` names the samples in messages (e.g. the
// CSV path). Throws vic::Error with
//  - VIC_ERROR_BAD_INPUT "SOURCE: reason": fewer than 1000 samples or 10 s, stamps not increasing,
//    gaps lacking > 1 % of the samples, a non-finite value, a constant channel, or a mean
//    accelerometer norm outside [0.8, 1.2] g (not m/s^2, or not at rest);
//  - VIC_ERROR_NOT_OBSERVABLE "SOURCE: the recording is not static: ...": the unit moved;
//  - VIC_ERROR_DIVERGED: the likelihood has no interior maximum (named axis).
NoiseIdentification identify_imu_noise(const std::vector<ImuSample>& imu, const std::string& source);

}  // namespace vic
