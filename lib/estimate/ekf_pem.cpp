#include "estimate/ekf_pem.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "estimate/camera_only.hpp"
#include "estimate/ekf_filter.hpp"
#include "estimate/ekf_init.hpp"
#include "estimate/ekf_validation.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr int kMinFrames = 10;
constexpr double kShiftMargin = 0.05;  // s of IMU data kept beyond each frame for the time shift to move
constexpr double kMinPixelSigma = 1e-3;
constexpr double kMinLambda = 1e-9, kMaxLambda = 1e10;

std::string join_path(const std::string& root, const std::string& rel) { return root.empty() ? std::string() : root + "/" + rel; }

// Finite-difference steps per parameter (units of the group).
Eigen::VectorXd difference_steps(const EkfLayout& L) {
  Eigen::VectorXd h = Eigen::VectorXd::Constant(L.dim, 1e-6);
  if (L.accel_bias >= 0) h.segment<3>(L.accel_bias).setConstant(1e-5);
  if (L.gravity >= 0) h.segment<3>(L.gravity).setConstant(1e-5);
  return h;
}

std::vector<std::string> parameter_names(const EkfLayout& L) {
  std::vector<std::string> names(L.dim);
  auto put = [&](int offset, int n, const char* group) {
    for (int i = 0; offset >= 0 && i < n; ++i) names[offset + i] = std::string(group) + "[" + std::to_string(i) + "]";
  };
  put(L.rotation, 3, "extrinsic_rotation");
  put(L.translation, 3, "extrinsic_translation");
  put(L.gyro_bias, 3, "gyro_bias");
  put(L.accel_bias, 3, "accel_bias");
  put(L.gravity, 3, "gravity_target");
  put(L.timeshift, 1, "timeshift");
  put(L.S_g, 6, "gyro_scale_misalignment");
  put(L.T_g, 9, "gyro_g_sensitivity");
  put(L.S_a, 9, "accel_scale_misalignment");
  return names;
}

void check_inputs(const Dataset& d) {
  if (d.cameras.empty()) throw_bad_input(d.root, 0, "the dataset has no camera");
  if (d.cameras.size() > 1) {
    throw Error(VIC_ERROR_NOT_IMPLEMENTED,
                "ekf-pem calibrates one camera; the dataset has " + std::to_string(d.cameras.size()));
  }
  const CameraStream& cam = d.cameras[0];
  if (!cam.model) throw_bad_input(join_path(d.root, "camchain.yaml"), 0, cam.name + " has no camera model");
  if (cam.frames.empty()) {
    throw_bad_input(join_path(d.root, "mav0/" + cam.name + "/corners.csv"), 0,
                    cam.name + ": the target is never seen (no frame has corners)");
  }
  if (d.imu.size() < 2) throw_bad_input(join_path(d.root, "mav0/imu0/data.csv"), 0, "fewer than two IMU samples");
  const std::string imu_yaml = join_path(d.root, "imu.yaml");
  if (!d.has_imu_noise) {
    throw_bad_input(imu_yaml, 0, "no IMU noise model (imu.yaml): ekf-pem's process noise comes from its densities");
  }
  if (!(d.imu_noise.gyroscope_noise_density > 0.0) || !(d.imu_noise.accelerometer_noise_density > 0.0)) {
    throw_bad_input(imu_yaml, 0, "the gyroscope and accelerometer noise densities must be > 0 for ekf-pem");
  }
}

// The criterion's Jacobian D_theta eps (rows x dim) around theta, whose residuals are r0: forward
// differences (one EKF run per parameter) or sensitivity propagation (one differentiated run).
void criterion_jacobian(const EkfPredictor& ekf, const EkfTheta& theta, const EkfLayout& L, int frames,
                        const Eigen::VectorXd& r0, EkfDerivatives method, Eigen::MatrixXd* J) {
  const int rows = static_cast<int>(r0.size());
  Eigen::VectorXd rp(rows);
  if (method == EkfDerivatives::kSensitivity) {
    if (!ekf.run_sensitivity(theta, L, frames, rp.data(), J)) {
      throw Error(VIC_ERROR_DIVERGED, "ekf-pem: the EKF fails at the estimate");
    }
    return;
  }
  const Eigen::VectorXd h = difference_steps(L);
  J->resize(rows, L.dim);
  for (int j = 0; j < L.dim; ++j) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(L.dim);
    d(j) = h(j);
    if (!ekf.run(ekf_apply_step(theta, L, d), frames, rp.data())) {
      throw Error(VIC_ERROR_DIVERGED, "ekf-pem: the EKF fails near the estimate (a frame leaves the IMU's span)");
    }
    J->col(j) = (rp - r0) / h(j);
  }
}

}  // namespace

CalibrationResult calibrate_ekf_pem(const Dataset& dataset, const CalibrationOptions& options,
                                    const EkfPemOptions& ekf_options) {
  const Clock::time_point t_start = Clock::now();
  check_inputs(dataset);
  if (!(options.imu_noise_scale > 0.0) || !std::isfinite(options.imu_noise_scale)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "ekf-pem: imu_noise_scale must be > 0");
  }
  if (!(ekf_options.validation_fraction >= 0.0 && ekf_options.validation_fraction < 1.0)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "ekf-pem: validation_fraction must lie in [0, 1)");
  }
  // What Hol 2010's model does not contain is refused, never silently ignored (batch-ml has it).
  if (options.extra_groups != 0) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                "ekf-pem estimates only the --imu-model preset and the time shift; extra parameter groups "
                "(line delay, camera intrinsics, single IMU groups) need --backend batch-ml");
  }
  if (options.robust_loss != CalibrationOptions::RobustLoss::kNone) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "ekf-pem has no robust loss; use --backend batch-ml");
  }
  if (options.bias_walk_scale != 1.0) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                "ekf-pem models constant biases (Hol 2010 eq. 21): a bias-walk scale needs --backend batch-ml");
  }
  if (options.initial_line_delay.value_or(0.0) != 0.0) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                "ekf-pem models a global shutter: a line delay needs --backend batch-ml");
  }
  if (!(options.outlier_rejection_sigmas >= 0.0)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "ekf-pem: outlier_rejection_sigmas must be >= 0");
  }
  const CameraStream& cam = dataset.cameras[0];
  const std::string corners_file = join_path(dataset.root, "mav0/" + cam.name + "/corners.csv");
  const int64_t t0_ns = dataset.imu.front().t_ns;
  const double imu_first = 0.0, imu_last = 1e-9 * static_cast<double>(dataset.imu.back().t_ns - t0_ns);
  const bool fixed_timeshift = !options.estimate_timeshift || (options.fixed_groups & param_group_bit(ParamGroup::kTimeshift));
  CalibrationResult result;
  result.backend = "ekf-pem";
  result.imu_model = options.imu_model;

  // 2. Camera-only consistency check.
  const CameraOnlyFit fit = fit_camera_only(
      *cam.model, cam.frames, camera_only_options(options.pixel_sigma_px, options.outlier_rejection_sigmas));
  const double sigma_px = std::max(fit.sigma_px, kMinPixelSigma);
  std::vector<EkfFrame> all_frames;
  for (size_t k = 0; k < cam.frames.size(); ++k) {
    if (!fit.frames[k].valid) continue;
    EkfFrame f;
    f.t_cam = 1e-9 * static_cast<double>(cam.frames[k].t_ns - t0_ns);
    for (int i : fit.frames[k].inliers) f.observations.push_back(cam.frames[k].observations[i]);
    f.R_T_C = fit.frames[k].R_T_C;
    f.p_T_C = fit.frames[k].p_T_C;
    all_frames.push_back(std::move(f));
  }
  if (static_cast<int>(all_frames.size()) < kMinFrames) {
    throw_bad_input(corners_file, 0,
                    cam.name + ": only " + std::to_string(all_frames.size()) + " of " +
                        std::to_string(cam.frames.size()) + " frames give a target pose (at least " +
                        std::to_string(kMinFrames) + " are needed)");
  }

  // 3. Initial guess.
  EkfInitialGuess guess = ekf_initial_guess(dataset.imu, t0_ns, dataset.imu_noise, all_frames, !fixed_timeshift,
                                            options.initial_timeshift.value_or(0.0), options.gravity);
  EkfTheta theta = guess.theta;
  if (options.initial_timeshift) theta.timeshift = *options.initial_timeshift;
  if (options.initial_T_cam_imu) {
    theta.R_C_B = options.initial_T_cam_imu->topLeftCorner<3, 3>();
    theta.p_B_C = -theta.R_C_B.transpose() * options.initial_T_cam_imu->topRightCorner<3, 1>();
  }
  if (options.initial_imu) theta.imu = *options.initial_imu;

  // Frames inside the IMU's span (with room for the time shift to move).
  std::vector<EkfFrame> frames;
  for (EkfFrame& f : all_frames) {
    const double t = f.t_cam + theta.timeshift;
    if (t - kShiftMargin >= imu_first && t + kShiftMargin <= imu_last) frames.push_back(std::move(f));
  }
  const int K = static_cast<int>(frames.size());
  if (K < kMinFrames) {
    throw_bad_input(join_path(dataset.root, "mav0/imu0/data.csv"), 0,
                    "the IMU covers only " + std::to_string(K) + " frames with a target pose; the IMU must record during every frame");
  }
  const int K_est = ekf_options.validation_fraction > 0.0
                        ? std::max(kMinFrames, static_cast<int>(std::lround((1.0 - ekf_options.validation_fraction) * K)))
                        : K;
  // The process noise: imu.yaml's white-noise densities times imu_noise_scale (Hol's biases are
  // constants: no random walk to scale).
  ImuNoise process_noise = dataset.imu_noise;
  process_noise.gyroscope_noise_density *= options.imu_noise_scale;
  process_noise.accelerometer_noise_density *= options.imu_noise_scale;
  const EkfPredictor ekf(*cam.model, dataset.imu, t0_ns, process_noise, std::move(frames), sigma_px);
  const EkfTheta theta_initial = theta;

  EkfLayout L;
  if (!(options.fixed_groups & param_group_bit(ParamGroup::kExtrinsicRotation))) L.rotation = L.add(3);
  if (!(options.fixed_groups & param_group_bit(ParamGroup::kExtrinsicTranslation))) L.translation = L.add(3);
  L.gyro_bias = L.add(3);
  L.accel_bias = L.add(3);
  if (!(options.fixed_groups & param_group_bit(ParamGroup::kGravityDirection))) L.gravity = L.add(3);
  if (!fixed_timeshift) L.timeshift = L.add(1);
  if (options.imu_model == VIC_IMU_SCALE_MISALIGNMENT || options.imu_model == VIC_IMU_SCALE_MISALIGNMENT_GSENS) {
    L.S_g = L.add(6);
    L.S_a = L.add(9);
  }
  if (options.imu_model == VIC_IMU_SCALE_MISALIGNMENT_GSENS) L.T_g = L.add(9);
  result.timing.initialisation_s = seconds_since(t_start);
  if (options.verbose) {
    std::fprintf(stderr,
                 "ekf-pem: %d frames (%d for estimation), %d parameters, corner noise %.3f px, rotation from %s "
                 "(%d static poses; Algorithm 2's 1-sigma %.3g mrad), initial time shift %.4f s\n",
                 K, K_est, L.dim, sigma_px, guess.rotation_method.c_str(), guess.static_poses,
                 1e3 * std::sqrt(guess.cov_rotation.trace()), theta.timeshift);
  }

  // 4. Levenberg-Marquardt on eq. 30.
  const int N = ekf.row_offset(K_est);
  Eigen::VectorXd r(N), r_trial(N);
  EkfRunInfo info_est, info_trial;
  auto run = [&](const EkfTheta& th, Eigen::VectorXd* out, EkfRunInfo* info) {
    const Clock::time_point t = Clock::now();
    const bool ok = ekf.run(th, K_est, out->data(), info);
    result.timing.integration_s += seconds_since(t);
    return ok;
  };
  if (!run(theta, &r, &info_est)) throw Error(VIC_ERROR_DIVERGED, "ekf-pem: the EKF fails at the initial guess");
  double cost = r.squaredNorm();
  Eigen::MatrixXd J, A;
  Eigen::VectorXd g;
  bool need_jacobian = true, converged = false;
  double lambda = 0.0, nu = 2.0;
  int iterations = 0;
  while (iterations < options.max_iterations) {
    if (need_jacobian) {
      ++iterations;
      Clock::time_point t = Clock::now();
      criterion_jacobian(ekf, theta, L, K_est, r, ekf_options.derivatives, &J);
      result.timing.integration_s += seconds_since(t);
      t = Clock::now();
      A.setZero(L.dim, L.dim);
      A.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
      A = A.selfadjointView<Eigen::Lower>();
      g = J.transpose() * r;
      result.timing.linearisation_s += seconds_since(t);
      need_jacobian = false;
    }
    const Clock::time_point t_solve = Clock::now();
    Eigen::MatrixXd A_damped = A;
    A_damped.diagonal() += lambda * A.diagonal();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A_damped);
    const Eigen::VectorXd step = -ldlt.solve(g);
    result.timing.solve_s += seconds_since(t_solve);
    const double predicted = -(2.0 * step.dot(g) + step.dot(A * step));  // decrease of eps^T eps
    if (!(predicted > 0.0) || !step.allFinite()) {
      if (lambda == 0.0 && ldlt.info() == Eigen::Success && predicted <= 0.0 && step.allFinite()) {
        converged = true;  // at the minimum to rounding
        break;
      }
      lambda = std::max(lambda * nu, kMinLambda);
      nu *= 2.0;
      if (lambda > kMaxLambda) throw Error(VIC_ERROR_DIVERGED, "ekf-pem: the damped normal equations stay singular");
      continue;
    }
    if (lambda == 0.0 && predicted / (cost / N) < kEkfConvergedDecrease) {
      converged = true;
      break;
    }
    const EkfTheta trial = ekf_apply_step(theta, L, step);
    const bool ok = run(trial, &r_trial, &info_trial);
    const double cost_trial = ok ? r_trial.squaredNorm() : INFINITY;
    const double rho = (cost - cost_trial) / predicted;
    if (options.verbose) {
      std::fprintf(stderr, "ekf-pem: iteration %d cost %.6g -> %.6g (predicted decrease %.3g) lambda %.2g\n",
                   iterations, cost, cost_trial, predicted, lambda);
    }
    if (ok && rho > 0.0) {
      theta = trial;
      r.swap(r_trial);
      cost = cost_trial;
      info_est = info_trial;
      if (lambda == 0.0 && predicted / (cost / N) < kEkfFinalStepDecrease) {
        // A Gauss-Newton step below about one sigma: the next would change nothing that matters;
        // the covariance below uses the Jacobian at this step's start.
        converged = true;
        break;
      }
      need_jacobian = true;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));  // Nielsen 1999
      if (lambda < kMinLambda) lambda = 0.0;
      nu = 2.0;
    } else {
      lambda = std::max(lambda * nu, kMinLambda);
      nu *= 2.0;
      if (lambda > kMaxLambda) throw Error(VIC_ERROR_DIVERGED, "ekf-pem: no step lowers the criterion");
    }
  }

  // 5. Hol 2010 eq. 31 at the estimate (A from the Jacobian there, or at the start of a final step
  // below one sigma; a fresh one if the loop ran out of iterations).
  const Clock::time_point t_cov = Clock::now();
  if (need_jacobian) {
    criterion_jacobian(ekf, theta, L, K_est, r, ekf_options.derivatives, &J);
    A.setZero(L.dim, L.dim);
    A.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
    A = A.selfadjointView<Eigen::Lower>();
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE, "ekf-pem: the criterion's Gauss-Newton matrix is singular at the estimate");
  }
  const Eigen::MatrixXd cov = (cost / N) * llt.solve(Eigen::MatrixXd::Identity(L.dim, L.dim));

  // 6. Validation: the EKF over every frame with the estimate and with the initial guess.
  const int N_all = ekf.row_offset(K);
  Eigen::VectorXd r_all(N_all), log_s_all(N_all);
  const int first_validation = ekf_options.validation_fraction > 0.0 ? K_est : 0;
  const int v0 = ekf.row_offset(first_validation);
  auto validation = [&](const EkfTheta& th, InnovationStatistics* s) {
    if (!ekf.run(th, K, r_all.data(), nullptr, log_s_all.data())) return false;
    *s = innovation_statistics(r_all.data() + v0, N_all - v0);
    s->frames = K - first_validation;
    const double sum_sq = r_all.tail(N_all - v0).squaredNorm(), sum_log_s = log_s_all.tail(N_all - v0).sum();
    s->log_likelihood = -0.5 * (sum_sq + sum_log_s) / std::max(N_all - v0, 1) - 0.5 * std::log(2.0 * M_PI);
    return true;
  };
  if (!validation(theta, &result.validation_innovations)) {
    throw Error(VIC_ERROR_DIVERGED, "ekf-pem: the EKF fails at the estimate");
  }
  validation(theta_initial, &result.validation_innovations_initial);
  result.timing.covariance_s = seconds_since(t_cov);

  // The result.
  auto sd = [&](int offset, int i) { return offset >= 0 ? std::sqrt(std::max(cov(offset + i, offset + i), 0.0)) : 0.0; };
  CameraCalibration cc;
  cc.name = cam.name;
  cc.T_cam_imu.setIdentity();
  cc.T_cam_imu.topLeftCorner<3, 3>() = theta.R_C_B;
  cc.T_cam_imu.topRightCorner<3, 1>() = -theta.R_C_B * theta.p_B_C;
  cc.timeshift_cam_imu = theta.timeshift;
  for (int i = 0; i < 3; ++i) {
    cc.sigma_rotation_rad(i) = sd(L.rotation, i);
    cc.sigma_translation_m(i) = sd(L.translation, i);
  }
  cc.sigma_timeshift_s = sd(L.timeshift, 0);
  const int ext[2] = {L.rotation, L.translation};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      if (ext[a] >= 0 && ext[b] >= 0) cc.cov_extrinsic.block<3, 3>(3 * a, 3 * b) = cov.block<3, 3>(ext[a], ext[b]);
    }
  }
  cc.camera = cam.model;
  result.cameras.push_back(cc);
  result.imu = theta.imu;
  result.gyro_bias = theta.b_g;
  result.accel_bias = theta.b_a;
  result.gravity_target = theta.g_T;
  for (int i = 0; i < 6; ++i) {
    int rr, c;
    ekf_lower_entry(i, &rr, &c);
    result.sigma_S_g(rr, c) = sd(L.S_g, i);
  }
  for (int i = 0; i < 9; ++i) {
    result.sigma_T_g(i / 3, i % 3) = sd(L.T_g, i);
    result.sigma_S_a(i / 3, i % 3) = sd(L.S_a, i);
  }
  if (L.gravity >= 0) {
    // The tilt d of g_T = R_T_W Exp((d_x, d_y, 0)) g_W: dg = g R_T_W (-d_y, d_x, 0).
    const Eigen::Matrix3d R_T_W =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -theta.g_T.normalized()).toRotationMatrix();
    Eigen::Matrix<double, 2, 3> D;
    D.row(0) = R_T_W.col(1).transpose() / theta.g_T.norm();
    D.row(1) = -R_T_W.col(0).transpose() / theta.g_T.norm();
    const Eigen::Matrix2d cov_tilt = D * cov.block<3, 3>(L.gravity, L.gravity) * D.transpose();
    result.sigma_gravity_direction_rad = cov_tilt.diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  result.parameter_names = parameter_names(L);
  result.parameter_covariance = cov;
  result.converged = converged;
  result.iterations = iterations;
  result.pixel_sigma_px = sigma_px;
  result.outliers_removed = fit.removed_corners;
  result.frames_used = K;
  result.frames_dropped = static_cast<int>(cam.frames.size()) - K;
  // The one-step-ahead prediction errors of the estimation part (px per coordinate).
  result.reprojection_rms_px = N > 0 ? std::sqrt(info_est.sum_sq_px / N) : 0.0;
  result.normalized_cost = cost / N;
  result.visual_normalized_cost = cost / N;
  result.runtime_s = seconds_since(t_start);
  if (options.verbose) {
    std::fprintf(stderr,
                 "ekf-pem: %s after %d iterations, normalised cost %.4f, %d corners outside the camera model's "
                 "domain, validation variance %.4f (initial %.4f), "
                 "%.3f s (init %.3f, EKF runs %.3f, J^T J %.3f, solve %.3f, covariance and validation %.3f)\n",
                 converged ? "converged" : "NOT converged", iterations, result.normalized_cost,
                 info_est.rejected_corners, result.validation_innovations.variance, result.validation_innovations_initial.variance,
                 result.runtime_s, result.timing.initialisation_s, result.timing.integration_s,
                 result.timing.linearisation_s, result.timing.solve_s, result.timing.covariance_s);
  }
  return result;
}

}  // namespace vic
