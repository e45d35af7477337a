// Statistics of one batch-ml fit's residuals (CalibrationResult::details): what `vic diagnose`
// compares between the measured data and data simulated from the fit (diagnose/simulated_comparison.hpp).
//
// With e = (du, dv) a corner's normalised residual (projected - measured) / sigma_px and n_k the
// corners of frame k:
//   chi-square per frame      c_k = sum |e|^2 / (2 n_k): its mean and standard deviation over frames
//                              (1 and ~1 / sqrt(n_k) for a correct model, less the fit's share);
//   whiteness (Ljung-Box)     the per-frame series s_k = sum du / sqrt(n_k) and its v twin (~N(0, 1)),
//                              Q(m) = N (N + 2) sum_{l=1..m} r_l^2 / (N - l) per series (Ljung & Box
//                              1978), the two series' Q summed (~ chi-square(2m) when white);
//   correlations              Pearson correlation over corners of |e|^2 with the frame's angular-rate
//                              magnitude |gyro - b_g| and specific-force magnitude |accel - b_a| (the IMU
//                              sample nearest the frame's exposure, biases of the frame's state), and
//                              with the corner's row distance from the middle row |v - (H - 1) / 2| (a
//                              rolling shutter's time offset grows with it, in both directions);
//   region bias               mean du and dv per cell of a 3 x 3 grid over the image, and
//                              B = sum over cells n_c (mean du_c^2 + mean dv_c^2) (~ chi-square(18)).
// With g_k (3 rows), a_k (6 rows: position, velocity given the attitude) and the walks w_g,k, w_a,k
// (3 rows each) interval k's whitened inertial residuals (estimate/result.hpp ImuIntervalResidual):
//   IMU chi-square            mean over intervals of |g_k|^2 / 3, |a_k|^2 / 6, |w_g,k|^2 / 3, |w_a,k|^2 / 3
//                              (below 1: the frame states absorb much of them, Neyman-Scott);
//   IMU whiteness             Ljung-Box Q(5) of each gyro row's series, summed over the 3 rows, and
//                              likewise of the 3 velocity rows of a_k ("accel");
//   spectra                   relative band powers (diagnose/residual_spectra.hpp) of the per-frame
//                              series s_k (u and v), of each gyro row and each velocity row.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "diagnose/residual_spectra.hpp"
#include "estimate/result.hpp"
#include "models/dataset.hpp"

namespace vic {

constexpr int kLjungBoxLags[3] = {1, 5, 10};
constexpr int kImuLjungBoxLag = 5;
// The axes whose spectra are compared: the per-frame visual series, the gyro and velocity rows.
constexpr int kSpectrumAxes = 8;
constexpr const char* kSpectrumAxisNames[kSpectrumAxes] = {"du",      "dv",      "gyro_x",  "gyro_y",
                                                           "gyro_z",  "accel_x", "accel_y", "accel_z"};

struct ResidualStatistics {
  int frames = 0;
  int corners = 0;
  double chi2_per_frame_mean = 0.0;
  double chi2_per_frame_std = 0.0;
  double ljung_box_q[3] = {0.0, 0.0, 0.0};  // at kLjungBoxLags
  double corr_angular_rate = 0.0;
  double corr_specific_force = 0.0;
  double corr_image_row = 0.0;
  Eigen::Matrix3d region_mean_du = Eigen::Matrix3d::Zero();  // (row cell, column cell), top-left first
  Eigen::Matrix3d region_mean_dv = Eigen::Matrix3d::Zero();
  Eigen::Matrix3i region_corners = Eigen::Matrix3i::Zero();
  double region_bias_chi2 = 0.0;
  int imu_intervals = 0;
  double imu_gyro_chi2 = 0.0;
  double imu_accel_chi2 = 0.0;
  double imu_gyro_walk_chi2 = 0.0;
  double imu_accel_walk_chi2 = 0.0;
  double imu_gyro_ljung_box_q = 0.0;   // at kImuLjungBoxLag
  double imu_accel_ljung_box_q = 0.0;
  std::array<std::array<double, kSpectrumBands>, kSpectrumAxes> band_power{};  // per axis, per band
};

// The scalar statistics compared against simulation, by name ("chi2_per_frame_mean", ...,
// "imu_gyro_chi2", ..., "band_power_du_low", ...).
std::vector<std::pair<std::string, double>> scalar_statistics(const ResidualStatistics& s);

// `fit` must hold details; `dataset`: the data it was fitted to (its IMU samples and camera size).
// Throws vic::Error(VIC_ERROR_INVALID_ARGUMENT) without details or with fewer than 12 frames.
ResidualStatistics residual_statistics(const Dataset& dataset, const CalibrationResult& fit);

}  // namespace vic
