// The ekf-pem backend: Hol, Schon & Gustafsson 2010, gray-box identification of the camera-IMU
// calibration by the prediction-error method.
//
// Pipeline:
//  1. Input checks as batch-ml (a camera that sees the target, IMU samples over the frames, noise
//     densities > 0); vic::Error(VIC_ERROR_BAD_INPUT, "FILE:LINE: reason").
//  2. Camera-only consistency check (camera_only.hpp): per-frame target poses (for the initial
//     guess and the EKF's initial state), spurious corners removed, the corner noise sigma_px
//     (R = sigma_px^2 I) unless CalibrationOptions::pixel_sigma_px is given.
//  3. Initial guess (ekf_init.hpp): Algorithm 2 from static poses of a level target, else the
//     rate alignment of estimate/init.hpp; p_B_C = 0, b_a = 0, g_T from the mean specific force.
//  4. The frames split into an estimation part (the first 1 - validation_fraction) and a validation
//     part (Hol 2010 Sec. 5). Levenberg-Marquardt (Nielsen's damping update) on the criterion of
//     eq. 30, V = 1/2 eps^T eps over the estimation part's normalised innovations (eq. 29, from the
//     EKF of ekf_filter.hpp), in theta = (d in R_C_B = R^ Exp(d), p_B_C, b_g, b_a, g_T) (eq. 21)
//     plus the time shift (unless --no-timeshift) and the IMU model's S_g (lower triangle), S_a
//     (full) and T_g (scale-misalignment-gsens). D_theta eps by forward differences (default) or
//     sensitivity propagation (EkfDerivatives below; bench_ekf_pem derivatives compares them). Converged when the Gauss-Newton
//     step's predicted decrease of eps^T eps, in units of the residual variance eps^T eps / N, is
//     below kEkfConvergedDecrease (the step is then far below one sigma and not taken), or after
//     an accepted undamped step whose predicted decrease was below kEkfFinalStepDecrease (about one
//     sigma: the covariance then uses the Jacobian at that step's start).
//  5. Cov theta = eps^T eps / N (D_theta eps^T D_theta eps)^-1 (eq. 31) at the estimate, into the
//     sigma fields (the extrinsic rotation's sigma is that of d, the translation's that of p_imu_cam
//     = p_B_C).
//  6. The EKF over all frames with the estimate and with the initial guess: the validation part's
//     normalised innovations (ekf_validation.hpp) into validation_innovations(_initial).
// CalibrationOptions::imu_noise_scale multiplies the process noise (imu.yaml's white-noise
// densities); outlier_rejection_sigmas sets the camera-only check's bound. What Hol's model does not
// contain is refused with VIC_ERROR_INVALID_ARGUMENT, never ignored: extra_groups, a robust loss, a
// bias_walk_scale other than 1 (the biases are constants) and a non-zero initial_line_delay.
// Fixed groups (CalibrationOptions::fixed_groups) honoured: extrinsic rotation, extrinsic
// translation, time shift, gravity_direction (holds g_T). Biases are reported as the constants of
// Hol's model. One camera; timing: integration_s = the EKF runs, linearisation_s = forming
// J^T J and J^T eps, solve_s = the damped solves, covariance_s = eq. 31 and the validation runs.
#pragma once

#include "estimate/calibrate.hpp"

namespace vic {

constexpr double kEkfConvergedDecrease = 1e-2;
constexpr double kEkfFinalStepDecrease = 1.0;
constexpr double kEkfDefaultValidationFraction = 0.3;

// D_theta eps: forward differences (one EKF run per parameter, the default: bench_ekf_pem
// derivatives measures them 2.2-2.6x faster than sensitivity propagation, with estimates within
// 4e-4 sigma of the exact-derivative ones on EuRoC), or sensitivity propagation
// (EkfPredictor::run_sensitivity: the exact derivative of the filter in one pass, at about the cost
// of central differences; the reference the tests and the benchmark check forward differences with).
enum class EkfDerivatives { kForwardDifference, kSensitivity };

struct EkfPemOptions {
  // Share of the frames (the last ones) kept for validation; 0: estimate on all frames (the
  // validation statistics are then those of the whole data).
  double validation_fraction = kEkfDefaultValidationFraction;
  EkfDerivatives derivatives = EkfDerivatives::kForwardDifference;
};

CalibrationResult calibrate_ekf_pem(const Dataset& dataset, const CalibrationOptions& options,
                                    const EkfPemOptions& ekf_options = EkfPemOptions());

}  // namespace vic
