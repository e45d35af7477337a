#include "estimate/batch_ml.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "estimate/batch_problem.hpp"
#include "estimate/batch_system.hpp"
#include "estimate/camera_only.hpp"
#include "estimate/init.hpp"
#include "estimate/observability.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kTimeshiftSearchRange = 0.2;  // s
// IMU data needed beyond each frame (s) so that the time shift can move during the solve.
constexpr double kShiftMargin = 0.02;
constexpr int kMinFrames = 10;
// At most this share of the frames with a pose may lie outside the IMU's span (dropped); more is bad
// input rather than a calibration of what is left.
constexpr double kMaxUncoveredFraction = 0.05;
// An IMU gap longer than this many median sample periods is bad input.
constexpr double kMaxGapPeriods = 20.0;
// The corner noise is never taken below this (px): noise-free data would give infinite weights.
constexpr double kMinPixelSigma = 1e-3;
// The specific force integrated over the dataset must give |g| in this range (m/s^2).
constexpr double kMinGravity = 7.0, kMaxGravity = 12.6;
constexpr double kMinLambda = 1e-9, kMaxLambda = 1e10;

std::string fmt(double x, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

std::string join_path(const std::string& root, const std::string& rel) { return root.empty() ? std::string() : root + "/" + rel; }

unsigned estimated_groups(const CalibrationOptions& o, int num_camera_params) {
  unsigned g = param_group_bit(ParamGroup::kExtrinsicRotation) | param_group_bit(ParamGroup::kExtrinsicTranslation) |
               param_group_bit(ParamGroup::kGravityDirection) | imu_model_groups(o.imu_model) | o.extra_groups;
  if (o.estimate_timeshift) g |= param_group_bit(ParamGroup::kTimeshift);
  if (num_camera_params == 0) g &= ~param_group_bit(ParamGroup::kCameraIntrinsics);
  return g & ~o.fixed_groups & kAllParamGroups;
}

BatchRobustLoss robust_loss_of(const CalibrationOptions& o) {
  BatchRobustLoss l;
  l.threshold = o.robust_threshold_sigmas;
  switch (o.robust_loss) {
    case CalibrationOptions::RobustLoss::kNone: l.kind = BatchRobustLoss::Kind::kNone; break;
    case CalibrationOptions::RobustLoss::kHuber: l.kind = BatchRobustLoss::Kind::kHuber; break;
    case CalibrationOptions::RobustLoss::kCauchy: l.kind = BatchRobustLoss::Kind::kCauchy; break;
  }
  return l;
}

void check_options(const CalibrationOptions& o) {
  auto bad = [](const std::string& what) { throw Error(VIC_ERROR_INVALID_ARGUMENT, "batch-ml: " + what); };
  if (!(o.imu_noise_scale > 0.0) || !std::isfinite(o.imu_noise_scale)) bad("imu_noise_scale must be > 0");
  if (!(o.bias_walk_scale > 0.0) || !std::isfinite(o.bias_walk_scale)) bad("bias_walk_scale must be > 0");
  if (o.robust_loss != CalibrationOptions::RobustLoss::kNone &&
      (!(o.robust_threshold_sigmas > 0.0) || !std::isfinite(o.robust_threshold_sigmas))) {
    bad("robust_threshold_sigmas must be > 0");
  }
  if (o.initial_line_delay && !std::isfinite(*o.initial_line_delay)) bad("initial_line_delay must be finite");
  if (!(o.outlier_rejection_sigmas >= 0.0)) bad("outlier_rejection_sigmas must be >= 0");
  if ((o.extra_groups | o.fixed_groups) & ~kAllParamGroups) bad("unknown parameter group bits");
}

// Score tests of every group not estimated (result.hpp ScoreTest) from S and s of the full model:
// S_{E+G} x = s_{E+G}, statistic = s_{E+G}^T x - s_E^T S_EE^-1 s_E. A group whose information is
// singular given the estimated ones (it cannot be determined from these data) is left out.
std::vector<ScoreTest> score_tests(const Eigen::MatrixXd& S, const Eigen::VectorXd& s, unsigned estimated,
                                   const ParamLayout& layout, const BatchParameters& at) {
  std::vector<int> E;
  for (int g = 0; g < kNumParamGroups; ++g) {
    const ParamGroup group = static_cast<ParamGroup>(g);
    if (!(estimated & param_group_bit(group))) continue;
    for (int i = 0; i < layout.dim(group); ++i) E.push_back(layout.offset(group) + i);
  }
  auto sub = [&](const std::vector<int>& idx, Eigen::MatrixXd* M, Eigen::VectorXd* v) {
    const int n = static_cast<int>(idx.size());
    M->resize(n, n);
    v->resize(n);
    for (int a = 0; a < n; ++a) {
      (*v)(a) = s(idx[a]);
      for (int b = 0; b < n; ++b) (*M)(a, b) = S(idx[a], idx[b]);
    }
  };
  Eigen::MatrixXd M;
  Eigen::VectorXd v;
  sub(E, &M, &v);
  double base = 0.0;
  if (!E.empty()) {
    const Eigen::LLT<Eigen::MatrixXd> llt(M);
    if (llt.info() != Eigen::Success) return {};
    base = v.dot(llt.solve(v));
  }
  std::vector<ScoreTest> out;
  for (int g = 0; g < kNumParamGroups; ++g) {
    const ParamGroup group = static_cast<ParamGroup>(g);
    const int n = layout.dim(group);
    if ((estimated & param_group_bit(group)) || n == 0) continue;
    std::vector<int> idx = E;
    for (int i = 0; i < n; ++i) idx.push_back(layout.offset(group) + i);
    sub(idx, &M, &v);
    const Eigen::LLT<Eigen::MatrixXd> llt(M);
    if (llt.info() != Eigen::Success) continue;
    const Eigen::VectorXd x = llt.solve(v);
    ScoreTest t;
    t.name = param_group_name(group);
    t.dof = n;
    t.statistic = std::max(0.0, v.dot(x) - base);
    t.step = x.tail(n);
    t.estimate = parameter_group_value(at, group);
    if (group == ParamGroup::kExtrinsicRotation || group == ParamGroup::kGravityDirection) {
      t.estimate = t.step;
    } else {
      // The group's value after the step: apply it alone.
      BatchParameters p = at;
      VectorFullParams d = VectorFullParams::Zero(layout.full_dim());
      d.segment(layout.offset(group), n) = t.step;
      apply_parameter_step(d, &p);
      t.estimate = parameter_group_value(p, group);
    }
    out.push_back(std::move(t));
  }
  return out;
}

void check_inputs(const Dataset& d) {
  if (d.cameras.empty()) throw_bad_input(d.root, 0, "the dataset has no camera");
  if (d.cameras.size() > 1) {
    throw Error(VIC_ERROR_NOT_IMPLEMENTED, "batch-ml calibrates one camera; the dataset has " +
                                               std::to_string(d.cameras.size()));
  }
  const CameraStream& cam = d.cameras[0];
  const std::string corners = join_path(d.root, "mav0/" + cam.name + "/corners.csv");
  const std::string imu_csv = join_path(d.root, "mav0/imu0/data.csv");
  const std::string imu_yaml = join_path(d.root, "imu.yaml");
  if (!cam.model) throw_bad_input(join_path(d.root, "camchain.yaml"), 0, cam.name + " has no camera model");
  if (cam.frames.empty()) throw_bad_input(corners, 0, cam.name + ": the target is never seen (no frame has corners)");
  if (d.imu.size() < 2) throw_bad_input(imu_csv, 0, "fewer than two IMU samples");
  if (!d.has_imu_noise) {
    throw_bad_input(imu_yaml, 0, "no IMU noise model (imu.yaml): batch-ml weighs the IMU by its noise densities");
  }
  const ImuNoise& n = d.imu_noise;
  if (!(n.gyroscope_noise_density > 0.0) || !(n.gyroscope_random_walk > 0.0) ||
      !(n.accelerometer_noise_density > 0.0) || !(n.accelerometer_random_walk > 0.0)) {
    throw_bad_input(imu_yaml, 0, "every noise density and random walk must be > 0 for batch-ml");
  }
  // The IMU must overlap the frames.
  const double to_s = 1e-9;
  const int64_t imu_first = d.imu.front().t_ns, imu_last = d.imu.back().t_ns;
  const int64_t cam_first = cam.frames.front().t_ns, cam_last = cam.frames.back().t_ns;
  const int64_t search = static_cast<int64_t>(kTimeshiftSearchRange * 1e9);
  if (cam_last + search < imu_first || cam_first - search > imu_last) {
    const double origin = static_cast<double>(std::min(imu_first, cam_first));
    auto rel = [&](int64_t t) { return fmt(to_s * (static_cast<double>(t) - origin), 6); };
    throw_bad_input(imu_csv, 0,
                    "the IMU samples (t = " + rel(imu_first) + " .. " + rel(imu_last) + " s) do not cover the " +
                        cam.name + " frames (t = " + rel(cam_first) + " .. " + rel(cam_last) +
                        " s, both from the earlier first stamp); the IMU must record while the camera sees the target");
  }
  // No gap in the IMU over the frames' span.
  std::vector<int64_t> dts;
  dts.reserve(d.imu.size());
  for (size_t i = 1; i < d.imu.size(); ++i) dts.push_back(d.imu[i].t_ns - d.imu[i - 1].t_ns);
  std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
  const double median = static_cast<double>(dts[dts.size() / 2]);
  for (size_t i = 1; i < d.imu.size(); ++i) {
    const int64_t a = d.imu[i - 1].t_ns, b = d.imu[i].t_ns;
    if (b < cam_first - search || a > cam_last + search) continue;
    if (static_cast<double>(b - a) > kMaxGapPeriods * median) {
      throw_bad_input(imu_csv, static_cast<long>(i) + 2,
                      "the IMU has a gap of " + fmt(to_s * static_cast<double>(b - a)) +
                          " s (median sample period " + fmt(to_s * median * 1e3) +
                          " ms) during the camera frames; the IMU must cover every frame");
    }
  }
}

// Minimal rotation taking e_z to u (unit).
Eigen::Matrix3d rotation_z_to(const Eigen::Vector3d& u) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), u).toRotationMatrix();
}

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void throw_if_not_observable(const std::vector<ParameterGroupReport>& reports, const char* when) {
  std::string message;
  for (int g = 0; g < kNumParamGroups; ++g) {
    const ParameterGroupReport& r = reports[g];
    if (r.estimated && !r.observable) {
      message += (message.empty() ? "" : "; also ") + not_observable_message(static_cast<ParamGroup>(g), r);
    }
  }
  if (!message.empty()) throw Error(VIC_ERROR_NOT_OBSERVABLE, message + " (" + when + ")");
}

}  // namespace

CalibrationResult calibrate_batch_ml(const Dataset& dataset, const CalibrationOptions& options) {
  const Clock::time_point t_start = Clock::now();
  check_inputs(dataset);
  const CameraStream& cam = dataset.cameras[0];
  const std::string corners_file = join_path(dataset.root, "mav0/" + cam.name + "/corners.csv");
  check_options(options);
  const int64_t t0_ns = dataset.imu.front().t_ns;
  ImuNoise noise = dataset.imu_noise;
  noise.gyroscope_noise_density *= options.imu_noise_scale;
  noise.accelerometer_noise_density *= options.imu_noise_scale;
  noise.gyroscope_random_walk *= options.bias_walk_scale;
  noise.accelerometer_random_walk *= options.bias_walk_scale;
  const ImuIntegrator imu(dataset.imu, t0_ns, noise);
  CalibrationOptions opt = options;
  if (opt.fixed_groups & param_group_bit(ParamGroup::kTimeshift)) opt.estimate_timeshift = false;
  const unsigned groups = estimated_groups(opt, cam.model->num_params());
  const ParamLayout layout(cam.model->num_params());
  CalibrationResult result;
  result.backend = "batch-ml";
  result.imu_model = opt.imu_model;

  // 2. Camera-only consistency check.
  const CameraOnlyFit fit = fit_camera_only(
      *cam.model, cam.frames, camera_only_options(opt.pixel_sigma_px, opt.outlier_rejection_sigmas));
  std::vector<int> valid;
  for (int k = 0; k < static_cast<int>(cam.frames.size()); ++k) {
    if (fit.frames[k].valid) valid.push_back(k);
  }
  if (static_cast<int>(valid.size()) < kMinFrames) {
    throw_bad_input(corners_file, 0,
                    cam.name + ": only " + std::to_string(valid.size()) + " of " + std::to_string(cam.frames.size()) +
                        " frames give a target pose (at least " + std::to_string(kMinFrames) + " are needed)");
  }
  const double sigma_px = std::max(fit.sigma_px, kMinPixelSigma);
  auto t_cam_of = [&](int k) { return 1e-9 * static_cast<double>(cam.frames[k].t_ns - t0_ns); };

  // 3. Initialisation.
  std::vector<double> t_valid;
  std::vector<Eigen::Matrix3d> R_T_C_valid;
  std::vector<double> frame_dts;
  for (size_t i = 0; i < valid.size(); ++i) {
    t_valid.push_back(t_cam_of(valid[i]));
    R_T_C_valid.push_back(fit.frames[valid[i]].R_T_C);
    if (i > 0) frame_dts.push_back(t_valid[i] - t_valid[i - 1]);
  }
  const double frame_period = median_of(frame_dts);
  const std::vector<CameraRotationInterval> intervals = camera_rotation_intervals(t_valid, R_T_C_valid, 1.5 * frame_period);

  BatchEstimate est;
  BatchParameters& par = est.params;
  par.gravity = opt.gravity;
  par.camera_params = cam.model->params();
  if (opt.initial_line_delay) par.line_delay = *opt.initial_line_delay;
  if (opt.initial_imu) par.imu = *opt.initial_imu;
  if (opt.initial_timeshift) {
    par.timeshift = *opt.initial_timeshift;
  } else if (opt.estimate_timeshift) {
    par.timeshift = estimate_timeshift(imu, intervals, kTimeshiftSearchRange).timeshift;
  }
  Eigen::Vector3d b_g0 = Eigen::Vector3d::Zero();
  if (opt.initial_T_cam_imu) {
    par.R_C_B = opt.initial_T_cam_imu->topLeftCorner<3, 3>();
    par.p_B_C = -par.R_C_B.transpose() * opt.initial_T_cam_imu->topRightCorner<3, 1>();
  } else {
    const RotationEstimate rot = estimate_rotation(imu, intervals, par.timeshift);
    par.R_C_B = rot.R_C_B;
    b_g0 = rot.b_g;
  }

  // Frames with IMU data around them (the shift may still move by kShiftMargin).
  std::vector<BatchFrame> frames;
  std::vector<int> used;
  for (int k : valid) {
    const double t = t_cam_of(k) + par.timeshift;
    if (t - kShiftMargin < imu.t_first() || t + kShiftMargin > imu.t_last()) continue;
    BatchFrame f;
    f.t_ns = cam.frames[k].t_ns;
    f.t_cam = t_cam_of(k);
    for (int i : fit.frames[k].inliers) f.observations.push_back(cam.frames[k].observations[i]);
    frames.push_back(std::move(f));
    used.push_back(k);
  }
  const int uncovered = static_cast<int>(valid.size() - frames.size());
  if (static_cast<int>(frames.size()) < kMinFrames || uncovered > kMaxUncoveredFraction * static_cast<double>(valid.size())) {
    throw_bad_input(join_path(dataset.root, "mav0/imu0/data.csv"), 0,
                    "the IMU (t = " + fmt(imu.t_first(), 6) + " .. " + fmt(imu.t_last(), 6) + " s) covers only " +
                        std::to_string(frames.size()) + " of the " + std::to_string(valid.size()) + " " + cam.name +
                        " frames with a target pose (t = " + fmt(t_valid.front(), 6) + " .. " + fmt(t_valid.back(), 6) +
                        " s, camera clock); the IMU must record during every frame");
  }
  const int K = static_cast<int>(frames.size());

  // States from the camera poses: R_T_B = R_T_C R_C_B, p_T_B = p_T_C - R_T_B p_B_C.
  est.states.resize(K);
  for (int k = 0; k < K; ++k) {
    const FramePoseFit& f = fit.frames[used[k]];
    NavState& x = est.states[k];
    x.R_T_B = f.R_T_C * par.R_C_B;
    x.p_T_B = f.p_T_C - x.R_T_B * par.p_B_C;
    x.b_g = b_g0;
  }
  for (int k = 0; k < K; ++k) {
    const int a = std::max(k - 1, 0), b = std::min(k + 1, K - 1);
    est.states[k].v_T_B = (est.states[b].p_T_B - est.states[a].p_T_B) / (frames[b].t_cam - frames[a].t_cam);
  }
  // Gravity: sum over intervals of (v_k - v_k-1 - integral of R_T_B a~ dt) = g_T sum dt.
  {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (int k = 1; k < K; ++k) {
      NavState x = est.states[k - 1];
      x.v_T_B.setZero();
      ImuPrediction pred;
      imu.integrate(frames[k - 1].t_cam + par.timeshift, frames[k].t_cam + par.timeshift, x, par.imu,
                    Eigen::Vector3d::Zero(), ImuIntegrator::Jacobians::kNone, &pred);
      sum += est.states[k].v_T_B - est.states[k - 1].v_T_B - pred.end.v_T_B;
      total += pred.dt;
    }
    const Eigen::Vector3d g_T = sum / total;
    if (!(g_T.norm() >= kMinGravity && g_T.norm() <= kMaxGravity)) {
      throw_bad_input(join_path(dataset.root, "mav0/imu0/data.csv"), 0,
                      "the accelerometers, integrated along the camera's trajectory, give gravity " + fmt(g_T.norm()) +
                          " m/s^2 (expected about " + fmt(par.gravity) +
                          "); check that the accelerations are in m/s^2 and the IMU belongs to this camera");
    }
    par.R_T_W = rotation_z_to(-g_T.normalized());
  }
  result.timing.initialisation_s = seconds_since(t_start);
  if (opt.verbose) {
    std::fprintf(stderr,
                 "batch-ml: %d frames (%d dropped), %d spurious corners removed, corner noise %.3f px, "
                 "initial time shift %.4f s\n",
                 K, static_cast<int>(cam.frames.size()) - K, fit.removed_corners, sigma_px, par.timeshift);
  }

  // 4. Gauss-Newton / Levenberg-Marquardt.
  const BatchRobustLoss loss = robust_loss_of(opt);
  const BatchProblem problem(*cam.model, imu, std::move(frames), sigma_px, groups, loss);
  BatchSolver solver(opt.batch_solver);
  BatchLinearization lin[2];
  int cur = 0;
  auto linearize = [&](const BatchEstimate& at, BatchLinearization* out) {
    const bool ok = problem.linearize(at, out);
    result.timing.integration_s += out->integration_s;
    result.timing.linearisation_s += out->total_s - out->integration_s;
    return ok;
  };
  if (!linearize(est, &lin[cur])) throw Error(VIC_ERROR_DIVERGED, "batch-ml: the initial estimate cannot be evaluated");
  // The undamped Schur complement S (the parameters' information) of linearisation number S_of;
  // every undamped solve yields it.
  int lin_id[2] = {0, -1}, next_id = 1, S_of = -1;
  Eigen::MatrixXd S;
  auto schur_at_cur = [&](const char* when) {
    if (S_of == lin_id[cur]) return;
    const Clock::time_point t_cov = Clock::now();
    if (!solver.schur_complement(lin[cur].eq, &S)) {
      throw Error(VIC_ERROR_DIVERGED, std::string("batch-ml: the frame states are not determined ") + when);
    }
    S_of = lin_id[cur];
    result.timing.covariance_s += seconds_since(t_cov);
  };

  // Pure Gauss-Newton while steps succeed: a damping relative to diag(A) would slow the progress
  // along the weakly determined directions (e.g. the target tilt against the accelerometer biases).
  double lambda = 0.0, nu = 2.0;
  int iterations = 0;
  bool converged = false;
  BatchStep step;
  Eigen::MatrixXd S_step;
  while (iterations < opt.max_iterations) {
    ++iterations;
    const Clock::time_point t_solve = Clock::now();
    const bool solved = solver.solve(lin[cur].eq, lambda, &step, &S_step);
    result.timing.solve_s += seconds_since(t_solve);
    if (solved && lambda == 0.0) {
      S.swap(S_step);
      S_of = lin_id[cur];
    }
    if (iterations == 1) {
      // The observability check at the initial estimate, before any step.
      schur_at_cur("at the initial estimate");
      throw_if_not_observable(observability_report(S, problem.full_index(), layout), "at the initial estimate");
    }
    if (!solved) {
      lambda = std::max(lambda * nu, kMinLambda);
      nu *= 2.0;
      if (lambda > kMaxLambda) throw Error(VIC_ERROR_DIVERGED, "batch-ml: the damped normal equations stay singular");
      continue;
    }
    if (lambda == 0.0 && step.predicted_decrease < kFinalStepDecrease) {
      // A step below one sigma: the last one. Unless negligible it is taken and linearised once
      // more, so that the covariance and every residual statistic below are those of the returned
      // estimate (which stays at the step's start if, against the prediction, the cost rose).
      converged = true;
      if (step.predicted_decrease < kConvergedDecrease) break;
      BatchEstimate last = est;
      problem.apply(step, &last);
      if (linearize(last, &lin[1 - cur]) && lin[1 - cur].cost <= lin[cur].cost) {
        est = std::move(last);
        cur = 1 - cur;
        lin_id[cur] = next_id++;
      }
      break;
    }
    BatchEstimate trial = est;
    problem.apply(step, &trial);
    const bool ok = linearize(trial, &lin[1 - cur]);
    const double rho = ok ? (lin[cur].cost - lin[1 - cur].cost) / step.predicted_decrease : -1.0;
    if (opt.verbose) {
      std::fprintf(stderr, "batch-ml: iteration %d cost %.6g -> %.6g (predicted decrease %.3g) lambda %.2g\n",
                   iterations, lin[cur].cost, ok ? lin[1 - cur].cost : NAN, step.predicted_decrease, lambda);
    }
    if (ok && rho > 0.0) {
      est = std::move(trial);
      cur = 1 - cur;
      lin_id[cur] = next_id++;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));  // Nielsen 1999
      if (lambda < kMinLambda) lambda = 0.0;
      nu = 2.0;
    } else {
      lambda = std::max(lambda * nu, kMinLambda);
      nu *= 2.0;
      if (lambda > kMaxLambda) throw Error(VIC_ERROR_DIVERGED, "batch-ml: no step lowers the cost");
    }
  }
  const BatchLinearization& fin = lin[cur];

  // 5. Marginal covariance of the parameters and observability at the estimate.
  schur_at_cur("at the estimate");
  const Clock::time_point t_cov = Clock::now();
  result.observability = observability_report(S, problem.full_index(), layout);
  throw_if_not_observable(result.observability, "at the estimate");
  const int P = problem.num_params();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(P, P);
  if (P > 0) {
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() != Eigen::Success) {
      throw Error(VIC_ERROR_NOT_OBSERVABLE, "batch-ml: the parameters' information matrix is singular");
    }
    cov = llt.solve(Eigen::MatrixXd::Identity(P, P));
  }
  result.timing.covariance_s += seconds_since(t_cov);

  // The result.
  Eigen::MatrixXd cov_full = Eigen::MatrixXd::Zero(layout.full_dim(), layout.full_dim());
  for (int i = 0; i < P; ++i) {
    for (int j = 0; j < P; ++j) cov_full(problem.full_index()[i], problem.full_index()[j]) = cov(i, j);
  }
  auto sd = [&](int f) { return std::sqrt(std::max(cov_full(f, f), 0.0)); };
  CameraCalibration cc;
  cc.name = cam.name;
  cc.T_cam_imu.setIdentity();
  cc.T_cam_imu.topLeftCorner<3, 3>() = par.R_C_B;
  cc.T_cam_imu.topRightCorner<3, 1>() = -par.R_C_B * par.p_B_C;
  cc.timeshift_cam_imu = est.params.timeshift;
  cc.cov_extrinsic = cov_full.topLeftCorner<6, 6>();
  for (int i = 0; i < 3; ++i) {
    cc.sigma_rotation_rad(i) = sd(param_group_offset(ParamGroup::kExtrinsicRotation) + i);
    cc.sigma_translation_m(i) = sd(param_group_offset(ParamGroup::kExtrinsicTranslation) + i);
  }
  cc.sigma_timeshift_s = sd(param_group_offset(ParamGroup::kTimeshift));
  if ((groups & param_group_bit(ParamGroup::kLineDelay)) || par.line_delay != 0.0) {
    cc.line_delay = par.line_delay;
    cc.sigma_line_delay = sd(param_group_offset(ParamGroup::kLineDelay));
  }
  if (groups & param_group_bit(ParamGroup::kCameraIntrinsics)) {
    std::unique_ptr<CameraModel> refined = cam.model->clone();
    refined->set_params(par.camera_params);
    cc.camera = std::move(refined);
    cc.sigma_camera_params.resize(layout.camera_dim);
    for (int i = 0; i < layout.camera_dim; ++i) cc.sigma_camera_params(i) = sd(kFixedParamDim + i);
  } else {
    cc.camera = cam.model;
  }
  result.cameras.push_back(cc);
  result.imu = par.imu;
  for (ParamGroup g : {ParamGroup::kGyroScale, ParamGroup::kGyroMisalignment, ParamGroup::kAccelScale,
                       ParamGroup::kAccelMisalignment}) {
    const bool gyro = g == ParamGroup::kGyroScale || g == ParamGroup::kGyroMisalignment;
    for (int i = 0; i < layout.dim(g); ++i) {
      int r, c;
      imu_group_entry(g, i, &r, &c);
      (gyro ? result.sigma_S_g : result.sigma_S_a)(r, c) = sd(param_group_offset(g) + i);
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) result.sigma_T_g(r, c) = sd(param_group_offset(ParamGroup::kGyroGSensitivity) + 3 * r + c);
  }
  for (int i = 0; i < 2; ++i) result.sigma_gravity_direction_rad(i) = sd(param_group_offset(ParamGroup::kGravityDirection) + i);
  for (const NavState& x : est.states) {
    result.gyro_bias += x.b_g / K;
    result.accel_bias += x.b_a / K;
  }
  result.gravity_target = par.g_T();
  for (int i = 0; i < P; ++i) {
    const int f = problem.full_index()[i];
    const ParamGroup g = layout.group_of(f);
    result.parameter_names.push_back(std::string(param_group_name(g)) + "[" + std::to_string(f - layout.offset(g)) + "]");
  }
  result.parameter_covariance = cov;

  result.converged = converged;
  result.iterations = iterations;
  result.pixel_sigma_px = sigma_px;
  result.outliers_removed = fit.removed_corners;
  result.frames_used = K;
  result.frames_dropped = static_cast<int>(cam.frames.size()) - K;
  const int intervals_used = fin.inertial_rows / 15;
  const double dof = static_cast<double>(fin.visual_rows + fin.inertial_rows - 15 * K - P);
  result.reprojection_rms_px = fin.visual_rows > 0 ? std::sqrt(fin.sum_sq_px / fin.visual_rows) : 0.0;
  result.normalized_cost = dof > 0.0 ? fin.cost / dof : 0.0;
  result.visual_normalized_cost = fin.visual_rows > 0 ? fin.parts.visual / fin.visual_rows : 0.0;
  if (intervals_used > 0) {
    result.imu_residuals.gyro_rms_rad_s = std::sqrt(fin.sum_sq_rate.sum() / (3.0 * intervals_used));
    result.imu_residuals.accel_rms_m_s2 = std::sqrt(fin.sum_sq_accel.sum() / (3.0 * intervals_used));
    result.imu_residuals.normalized_cost = fin.inertial_cost / fin.inertial_rows;
  }
  result.cost_parts = fin.parts;
  if (!solver.log_determinant(fin.eq, &result.log_det_information)) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE, "batch-ml: the information matrix is singular at the estimate");
  }

  // Score tests and residual details: one more linearisation, at the final estimate, of the model
  // with every group free (for the details alone, of the fitted model).
  if (opt.score_tests || opt.keep_residual_details) {
    const Clock::time_point t_extra = Clock::now();
    const unsigned all = estimated_groups(opt, cam.model->num_params()) | (opt.score_tests ? kAllParamGroups : 0u);
    const BatchProblem full(*cam.model, imu, problem.frames(), sigma_px,
                            opt.score_tests ? (layout.camera_dim > 0 ? all : all & ~param_group_bit(ParamGroup::kCameraIntrinsics))
                                            : groups,
                            loss);
    BatchLinearization at_end;
    ResidualDetails details;
    if (!full.linearize(est, &at_end, opt.keep_residual_details ? &details : nullptr)) {
      throw Error(VIC_ERROR_DIVERGED, "batch-ml: the final estimate cannot be evaluated for the score tests");
    }
    if (opt.score_tests) {
      Eigen::MatrixXd S_all;
      Eigen::VectorXd s_all;
      if (!solver.reduce(at_end.eq, &S_all, &s_all)) {
        throw Error(VIC_ERROR_DIVERGED, "batch-ml: the frame states are not determined at the estimate");
      }
      result.score_tests = score_tests(S_all, s_all, groups, layout, est.params);
    }
    if (opt.keep_residual_details) {
      details.R_W_T = par.R_T_W.transpose();
      for (int k = 0; k < K; ++k) {
        const NavState& x = est.states[k];
        FrameStateEstimate f;
        f.t_ns = problem.frames()[k].t_ns;
        f.R_W_B = details.R_W_T * x.R_T_B;
        f.p_W_B = details.R_W_T * x.p_T_B;
        f.v_W_B = details.R_W_T * x.v_T_B;
        f.b_g = x.b_g;
        f.b_a = x.b_a;
        details.frames.push_back(f);
      }
      result.details = std::move(details);
    }
    result.timing.covariance_s += seconds_since(t_extra);
  }
  result.runtime_s = seconds_since(t_start);
  if (opt.verbose) {
    std::fprintf(stderr,
                 "batch-ml: %s after %d iterations, normalised cost %.4f, reprojection %.3f px, %.3f s "
                 "(init %.3f, integration %.3f, linearisation %.3f, solve %.3f, covariance %.3f)\n",
                 converged ? "converged" : "NOT converged", iterations, result.normalized_cost,
                 result.reprojection_rms_px, result.runtime_s, result.timing.initialisation_s,
                 result.timing.integration_s, result.timing.linearisation_s, result.timing.solve_s,
                 result.timing.covariance_s);
  }
  return result;
}

}  // namespace vic
