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
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimate/result.hpp"
#include "models/dataset.hpp"

namespace vic {

constexpr int kLjungBoxLags[3] = {1, 5, 10};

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
};

// The scalar statistics compared against simulation, by name ("chi2_per_frame_mean", ...).
std::vector<std::pair<std::string, double>> scalar_statistics(const ResidualStatistics& s);

// `fit` must hold details; `dataset`: the data it was fitted to (its IMU samples and camera size).
// Throws vic::Error(VIC_ERROR_INVALID_ARGUMENT) without details or with fewer than 12 frames.
ResidualStatistics residual_statistics(const Dataset& dataset, const CalibrationResult& fit);

}  // namespace vic
