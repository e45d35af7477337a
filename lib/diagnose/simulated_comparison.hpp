// Step 2 of the diagnosis: what the simulation gets wrong. The measured data's residual statistics
// (diagnose/residual_statistics.hpp) against those of data simulated from the fitted model.
//
// Simulation (parametric bootstrap). The project's simulator drives its analytic sinusoid
// trajectory (sim/trajectory.hpp) and cannot follow an estimated one, so the replicas are generated
// here directly from the fitted model, at the measured frame and IMU stamps:
//   trajectory  through the fit's frame states: per interval [t_k, t_k+1] (IMU clock, t_k = stamp +
//               timeshift_cam_imu) p_W_B(t) is the cubic Hermite of (p_k, v_k, p_k+1, v_k+1) and
//               R_W_B(t) = R_k Exp(phi(t)), phi the cubic Hermite of (0, w_k, Log(R_k^T R_k+1),
//               Jr^-1 w_k+1), w_k the mean of the neighbouring intervals' Log(R^T R') / dt; so every
//               replica passes through the fitted states exactly;
//   IMU         at each measured stamp: w_B = Jr(phi) phi', a_B = R_W_B^T (p_W_B'' - g_W),
//               g_W = R_W_T g_T, gyro = S_g w_B + T_g a_B + b_g + n_g, accel = S_a a_B + b_a + n_a
//               (Nikolic 2016 eq. 10, the fitted intrinsics), n white with the model's density x
//               sqrt(rate), and the biases a random walk drawn from the first state's fitted biases,
//               b_i+1 = b_i + sigma_b sqrt(t_i+1 - t_i) n (Nikolic 2016 eq. 9), sigma_b the model's
//               random-walk density (imu.yaml's x the model's walk scale);
//   corners     each kept corner's prediction by the fit (measured + sigma_px e) plus N(0, sigma_px^2).
// The base model is then fitted to each replica as to the measured data, and each statistic of
// the measured fit is compared with the replicas': z = (x - mean) / (sd sqrt(1 + 1/R)), which for
// Gaussian statistics is Student-t with R - 1 degrees of freedom under "the fitted model is the
// truth" (the prediction interval of one more draw); two-sided p-values, Holm-adjusted over the
// statistics at the family-wise level.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "diagnose/effects.hpp"
#include "diagnose/residual_statistics.hpp"
#include "estimate/result.hpp"
#include "models/dataset.hpp"

namespace vic {

struct StatisticComparison {
  std::string name;
  double measured = 0.0;
  double simulated_mean = 0.0;
  double simulated_sigma = 0.0;  // sample standard deviation over the replicas
  double z = 0.0;
  double p_value = 1.0;          // two-sided, Student-t with replicas - 1 dof
  double p_adjusted = 1.0;       // Holm over the statistics
  bool significant = false;      // p_adjusted <= family_alpha
};

struct SimulationComparison {
  std::string method = "replicas from the fitted states and noise model";
  int replicas = 0;              // 0: not run
  double family_alpha = 0.01;
  bool consistent = true;        // no statistic differs significantly
  ResidualStatistics measured;
  std::vector<ResidualStatistics> simulated;
  std::vector<StatisticComparison> statistics;  // in scalar_statistics() order
};

// Two-sided P(|T| > |t|) for T ~ Student-t with dof >= 1 integer degrees of freedom (Abramowitz &
// Stegun 26.7.3-4).
double student_t_two_sided_p(double t, int dof);

// One replica of `dataset` (the data `fit` was fitted to) simulated from the fit (see above);
// noise_scale multiplies the stated white-noise densities, walk_scale the stated random walks (the
// model's CalibrationOptions::imu_noise_scale and bias_walk_scale).
Dataset simulate_from_fit(const Dataset& dataset, const CalibrationResult& fit, double noise_scale, double walk_scale,
                          uint64_t seed);

// `fit`: the base model's fit to `dataset` with residual details. replicas >= 2. Throws what
// vic::calibrate throws for a replica's fit and VIC_ERROR_INVALID_ARGUMENT for bad arguments.
SimulationComparison compare_with_simulation(const Dataset& dataset, const DiagnosisModel& model,
                                             const CalibrationResult& fit, int replicas, double family_alpha,
                                             uint64_t seed);

}  // namespace vic
