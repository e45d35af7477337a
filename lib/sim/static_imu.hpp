// Static-IMU simulator: the samples of an IMU at rest, for noise identification (`vic noise`).
//
// Per axis of each triad, sample k (stamp t0_ns + k dt, dt = 1 / rate_hz, t_k = k dt) is
//   y_k = s + b_k + f_k + R t_k + n_k
// with s the true signal (w_B for the gyro, the specific force a_B for the accelerometer), and the
// noise definitions of the conventions (Kalibr's discrete-time reading of the imu.yaml densities):
//   white noise      n_k ~ N(0, (noise_density * sqrt(rate_hz))^2)
//   bias random walk b_{k+1} = b_k + w_k, w_k ~ N(0, (random_walk * sqrt(dt))^2), b_0 = initial_bias
//   bias instability f_k: flicker (1/f) noise of IEEE Std 952-1997 Annex C, two-sided PSD
//                    B^2 / (2 pi f) (one-sided B^2 / (pi f)), Allan deviation floor
//                    B sqrt(2 ln 2 / pi), made as a sum of first-order Gauss-Markov processes whose
//                    correlation times are spaced log-uniformly (3 per decade) over
//                    [flicker_tau_min_s, flicker_tau_max_s]: each has variance
//                    sigma^2 = ln(spacing) B^2 / pi, since a process of variance sigma^2 and
//                    correlation time T has one-sided PSD 4 sigma^2 T / (1 + (2 pi f T)^2) and the
//                    log-uniform sum of those is sigma^2 / (ln(spacing) f) inside the band. The Allan
//                    floor holds for tau from ~100 flicker_tau_min_s to ~flicker_tau_max_s / 10.
//                    Each process starts from its stationary distribution.
//   rate ramp        R t_k, t_k counted from the first sample (Allan variance R^2 tau^2 / 2)
// Random numbers: RandomStream (sim/random_stream.hpp) with the simulator's streams
// kGyroNoise, kGyroBiasWalk, kGyroBiasInstability and their accel twins, each drawn per sample in
// axis order x, y, z (the flicker stream: each axis's processes in turn), so one effect switched on
// or off leaves the others' draws unchanged. Same config, same samples, bit for bit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "models/dataset.hpp"

namespace vic {

// The noise of one triad, per axis. Units for the gyro [accel]: noise_density rad/s/sqrt(Hz)
// [m/s^2/sqrt(Hz)], random_walk rad/s^2/sqrt(Hz) [m/s^3/sqrt(Hz)], bias_instability B rad/s
// [m/s^2], rate_ramp R rad/s^2 [m/s^3], initial_bias rad/s [m/s^2].
struct StaticTriadNoise {
  Eigen::Vector3d noise_density = Eigen::Vector3d::Zero();
  Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_instability = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_ramp = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();
};

struct StaticImuConfig {
  uint64_t seed = 1;
  double duration_s = 60.0;
  double rate_hz = 200.0;
  int64_t t0_ns = 0;
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();                 // rad/s, true angular rate
  Eigen::Vector3d a_B = Eigen::Vector3d(0.0, 0.0, 9.81);         // m/s^2, specific force at rest
  StaticTriadNoise gyro;
  StaticTriadNoise accel;
  double flicker_tau_min_s = 0.01;    // band of the bias-instability (flicker) approximation
  double flicker_tau_max_s = 10000.0;
};

// A config whose three axes of each triad have the densities of `noise` (Kalibr imu.yaml values),
// rate noise.update_rate, no bias instability, ramp or initial bias.
StaticImuConfig static_imu_config_from(const ImuNoise& noise, double duration_s, uint64_t seed);

// floor(duration_s * rate_hz) + 1 samples with t_ns = t0_ns + round(k * 1e9 / rate_hz).
// Throws vic::Error(VIC_ERROR_INVALID_ARGUMENT) for a non-positive rate or duration, a negative
// noise strength, or an empty flicker band while some bias_instability is set.
std::vector<ImuSample> simulate_static_imu(const StaticImuConfig& config);

}  // namespace vic
