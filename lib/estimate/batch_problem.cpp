#include "estimate/batch_problem.hpp"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>

#include "common/error.hpp"

namespace vic {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

double BatchRobustLoss::rho(double r2) const {
  const double k = threshold;
  switch (kind) {
    case Kind::kNone: return r2;
    case Kind::kHuber: return r2 <= k * k ? r2 : 2.0 * k * std::sqrt(r2) - k * k;
    case Kind::kCauchy: return k * k * std::log1p(r2 / (k * k));
  }
  return r2;
}

double BatchRobustLoss::weight(double r2) const {
  const double k = threshold;
  switch (kind) {
    case Kind::kNone: return 1.0;
    case Kind::kHuber: return r2 <= k * k ? 1.0 : k / std::sqrt(r2);
    case Kind::kCauchy: return 1.0 / (1.0 + r2 / (k * k));
  }
  return 1.0;
}

BatchProblem::BatchProblem(const CameraModel& camera, const ImuIntegrator& imu, std::vector<BatchFrame> frames,
                           double sigma_px, unsigned estimated_groups, BatchRobustLoss loss)
    : camera_(camera),
      imu_(imu),
      frames_(std::move(frames)),
      sigma_px_(sigma_px),
      estimated_groups_(estimated_groups),
      loss_(loss),
      layout_(camera.num_params()) {
  for (int g = 0; g < kNumParamGroups; ++g) {
    const ParamGroup group = static_cast<ParamGroup>(g);
    if (!(estimated_groups & param_group_bit(group))) continue;
    for (int i = 0; i < layout_.dim(group); ++i) full_index_.push_back(layout_.offset(group) + i);
  }
}

bool BatchProblem::linearize(const BatchEstimate& at, BatchLinearization* out, ResidualDetails* details) const {
  const Clock::time_point start = Clock::now();
  const int K = num_frames();
  const int P = num_params();
  BatchNormalEquations& eq = out->eq;
  if (eq.num_frames != K || eq.num_params != P || static_cast<int>(eq.D.size()) != K) {
    eq.resize(K, P);
  } else {
    eq.set_zero();
  }
  out->cost = out->visual_cost = out->inertial_cost = out->sum_sq_px = 0.0;
  out->visual_rows = out->inertial_rows = out->corners_skipped = 0;
  out->parts = CostParts();
  out->sum_sq_rate.setZero();
  out->sum_sq_accel.setZero();
  out->integration_s = 0.0;
  if (details) {
    details->corners.clear();
    details->imu_intervals.clear();
  }
  const BatchParameters& par = at.params;

  // The camera at the estimate's intrinsics.
  std::unique_ptr<CameraModel> camera_at;
  const CameraModel* camera = &camera_;
  if (par.camera_params.size() == camera_.num_params() && par.camera_params != camera_.params()) {
    camera_at = camera_.clone();
    try {
      camera_at->set_params(par.camera_params);
    } catch (const Error&) {
      return false;  // a step left the model's valid parameters
    }
    camera = camera_at.get();
  }

  // The estimated parameters the visual terms touch, as (column, index in the visual parameter
  // vector (d, p_B_C, line_delay, camera_params)).
  const bool with_camera = (estimated_groups_ & param_group_bit(ParamGroup::kCameraIntrinsics)) != 0;
  const bool rolling = with_camera || (estimated_groups_ & param_group_bit(ParamGroup::kLineDelay)) || par.line_delay != 0.0;
  std::vector<std::pair<int, int>> visual_cols;
  std::vector<std::pair<int, int>> inertial_cols;  // (column, index in InertialJacobians::params)
  for (int c = 0; c < P; ++c) {
    const int f = full_index_[c];
    if (f < kInertialFirstParam) {
      visual_cols.emplace_back(c, f);
    } else if (f < kInertialFirstParam + kInertialParams) {
      inertial_cols.emplace_back(c, f - kInertialFirstParam);
    } else {
      visual_cols.emplace_back(c, 6 + f - param_group_offset(ParamGroup::kLineDelay));
    }
  }

  // Visual terms (Nikolic 2016 eqs. 20, 22).
  const double w_px = 1.0 / (sigma_px_ * sigma_px_);
  auto add_corner_stats = [&](int k, const Observation& o, const Eigen::Vector2d& e, double r2, double weight) {
    out->sum_sq_px += e.squaredNorm();
    out->parts.visual += r2;
    out->parts.visual_robust += loss_.rho(r2);
    out->visual_rows += 2;
    if (details) {
      CornerResidual c;
      c.frame = k;
      c.t_ns = frames_[k].t_ns;
      c.point_id = o.point_id;
      c.u = o.uv.x();
      c.v = o.uv.y();
      c.du = e.x() / sigma_px_;
      c.dv = e.y() / sigma_px_;
      c.weight = weight;
      details->corners.push_back(c);
    }
  };
  if (!rolling) {
    // Per frame, the sum of w G^T G over its corners mapped by the frame's T (batch_factors.hpp):
    // the 12 x 12 information of (dtheta, dp)_k and the extrinsics.
    for (int k = 0; k < K; ++k) {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      const Eigen::Matrix3d R_B_T = at.states[k].R_T_B.transpose();
      Eigen::Matrix<double, 2, 6> G;
      Eigen::Vector2d e;
      for (const Observation& o : frames_[k].observations) {
        if (!visual_residual_factored(*camera, R_B_T, at.states[k].p_T_B, par.R_C_B, par.p_B_C, o.p_T, o.uv, &e, &G)) {
          ++out->corners_skipped;
          continue;
        }
        const double r2 = w_px * e.squaredNorm();
        const double weight = loss_.weight(r2);
        H.noalias() += weight * G.transpose().lazyProduct(G);
        g.noalias() -= weight * (G.transpose() * e);
        add_corner_stats(k, o, e, r2, weight);
      }
      const Eigen::Matrix<double, 6, 12> T = visual_frame_map(R_B_T, par.p_B_C);
      const Eigen::Matrix<double, 12, 12> A = T.transpose().lazyProduct(H.lazyProduct(T));
      const Eigen::Matrix<double, 12, 1> b = T.transpose() * g;
      eq.D[k].topLeftCorner<6, 6>() += w_px * A.topLeftCorner<6, 6>();
      eq.b_x[k].head<6>() += w_px * b.head<6>();
      for (const auto& [ci, li] : visual_cols) {
        eq.B[k].col(ci).head<6>() += w_px * A.block<6, 1>(0, 6 + li);
        eq.b_p(ci) += w_px * b(6 + li);
        for (const auto& [cj, lj] : visual_cols) eq.A_pp(ci, cj) += w_px * A(6 + li, 6 + lj);
      }
    }
  } else {
    // Per corner: J = [J_state (9) | J_extrinsic (6) | J_line_delay (1) | J_camera (n)].
    const int n_cam = with_camera ? camera->num_params() : 0;
    const int m = 16 + n_cam;
    Eigen::MatrixXd H(m, m), Jc(2, m);
    Eigen::VectorXd g(m);
    VisualJacobians J;
    Eigen::Vector2d e;
    for (int k = 0; k < K; ++k) {
      H.setZero();
      g.setZero();
      const NavState& x = at.states[k];
      const Eigen::Vector3d w_B = imu_.body_rate(frames_[k].t_cam + par.timeshift, x, par.imu);
      for (const Observation& o : frames_[k].observations) {
        if (!visual_residual_rolling(*camera, x, w_B, par.R_C_B, par.p_B_C, par.line_delay, o.p_T, o.uv, &e, &J,
                                     with_camera)) {
          ++out->corners_skipped;
          continue;
        }
        const double r2 = w_px * e.squaredNorm();
        const double weight = loss_.weight(r2);
        Jc.leftCols<9>() = J.state;
        Jc.middleCols<6>(9) = J.extrinsic;
        Jc.col(15) = J.line_delay;
        if (n_cam > 0) Jc.rightCols(n_cam) = J.camera;
        H.selfadjointView<Eigen::Lower>().rankUpdate(Jc.transpose(), weight);
        g.noalias() -= weight * (Jc.transpose() * e);
        add_corner_stats(k, o, e, r2, weight);
      }
      H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
      eq.D[k].topLeftCorner<9, 9>() += w_px * H.topLeftCorner<9, 9>();
      eq.b_x[k].head<9>() += w_px * g.head<9>();
      for (const auto& [ci, li] : visual_cols) {
        eq.B[k].col(ci).head<9>() += w_px * H.block<9, 1>(0, 9 + li);
        eq.b_p(ci) += w_px * g(9 + li);
        for (const auto& [cj, lj] : visual_cols) eq.A_pp(ci, cj) += w_px * H(9 + li, 9 + lj);
      }
    }
  }
  out->visual_cost = out->parts.visual_robust;
  out->parts.visual_rows = out->visual_rows;

  // Inertial terms (Nikolic 2016 eqs. 21, 23).
  const Eigen::Vector3d g_T = par.g_T();
  const Eigen::Matrix<double, 3, 2> dg = par.d_gT_d_tilt();
  const ImuIntegrator::Jacobians jacobians = (estimated_groups_ & kImuIntrinsicGroups)
                                                 ? ImuIntegrator::Jacobians::kAll
                                                 : ImuIntegrator::Jacobians::kState;
  ImuPrediction pred;
  InertialJacobians J;
  Vector15d e;
  for (int k = 1; k < K; ++k) {
    const Clock::time_point t_int = Clock::now();
    const bool ok = imu_.integrate(frames_[k - 1].t_cam + par.timeshift, frames_[k].t_cam + par.timeshift,
                                   at.states[k - 1], par.imu, g_T, jacobians, &pred);
    out->integration_s += seconds_since(t_int);
    if (!ok) return false;
    inertial_residual(at.states[k - 1], at.states[k], pred, dg, &e, &J);

    // Whitening with Q_nav = L L^T.
    const Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt(pred.Q_nav);
    if (llt.info() != Eigen::Success) return false;
    Eigen::Matrix<double, 9, 9> L_inv = Eigen::Matrix<double, 9, 9>::Identity();
    llt.matrixL().solveInPlace(L_inv);
    const Eigen::Matrix<double, 9, 15> Wp = L_inv.lazyProduct(J.prev);
    const Eigen::Matrix<double, 9, 9> Wc = L_inv.lazyProduct(J.cur);
    const Eigen::Matrix<double, 9, kInertialParams> Wq_all = L_inv.lazyProduct(J.params);
    const Eigen::Matrix<double, 9, 1> we = L_inv * e.head<9>();

    double cost = we.squaredNorm();
    out->parts.gyro_white += we.head<3>().squaredNorm();
    out->parts.accel_white += we.tail<6>().squaredNorm();
    ImuIntervalResidual* detail = nullptr;
    if (details) {
      details->imu_intervals.emplace_back();
      detail = &details->imu_intervals.back();
      detail->t_start_ns = frames_[k - 1].t_ns;
      detail->gyro_white = we.head<3>();
      detail->accel_white = we.tail<6>();
    }
    eq.D[k - 1].noalias() += Wp.transpose().lazyProduct(Wp);
    eq.C[k].leftCols<9>().noalias() += Wp.transpose().lazyProduct(Wc);
    eq.D[k].topLeftCorner<9, 9>().noalias() += Wc.transpose().lazyProduct(Wc);
    eq.b_x[k - 1].noalias() -= Wp.transpose() * we;
    eq.b_x[k].head<9>().noalias() -= Wc.transpose() * we;
    if (!inertial_cols.empty()) {
      // Fixed-size products over all 27 inertial parameters, then the estimated ones scattered.
      const Eigen::Matrix<double, 15, kInertialParams> B_prev = Wp.transpose().lazyProduct(Wq_all);
      const Eigen::Matrix<double, 9, kInertialParams> B_cur = Wc.transpose().lazyProduct(Wq_all);
      const Eigen::Matrix<double, kInertialParams, kInertialParams> A_q = Wq_all.transpose().lazyProduct(Wq_all);
      const Eigen::Matrix<double, kInertialParams, 1> b_q = Wq_all.transpose() * we;
      for (const auto& [c, l] : inertial_cols) {
        eq.B[k - 1].col(c) += B_prev.col(l);
        eq.B[k].col(c).head<9>() += B_cur.col(l);
        eq.b_p(c) -= b_q(l);
        for (const auto& [ci, li] : inertial_cols) eq.A_pp(ci, c) += A_q(li, l);
      }
    }
    // Bias random walk rows: e_b = b_k - b_k-1 with variance sigma_b^2 dt.
    for (int i = 9; i < 15; ++i) {
      const double w = 1.0 / (i < 12 ? pred.var_b_g : pred.var_b_a);
      eq.D[k - 1](i, i) += w;
      eq.D[k](i, i) += w;
      eq.C[k](i, i) -= w;
      eq.b_x[k - 1](i) += w * e(i);
      eq.b_x[k](i) -= w * e(i);
      cost += w * e(i) * e(i);
      (i < 12 ? out->parts.gyro_bias_walk : out->parts.accel_bias_walk) += w * e(i) * e(i);
      if (detail) (i < 12 ? detail->gyro_bias_walk(i - 9) : detail->accel_bias_walk(i - 12)) = std::sqrt(w) * e(i);
    }
    out->inertial_cost += cost;
    out->inertial_rows += 15;
    out->sum_sq_rate += (e.segment<3>(0) / pred.dt).cwiseAbs2();
    out->sum_sq_accel += (e.segment<3>(6) / pred.dt).cwiseAbs2();
  }
  const int intervals = out->inertial_rows / 15;
  out->parts.gyro_white_rows = 3 * intervals;
  out->parts.accel_white_rows = 6 * intervals;
  out->parts.gyro_bias_walk_rows = 3 * intervals;
  out->parts.accel_bias_walk_rows = 3 * intervals;
  out->cost = out->visual_cost + out->inertial_cost;
  out->total_s = seconds_since(start);
  return std::isfinite(out->cost);
}

void BatchProblem::apply(const BatchStep& step, BatchEstimate* at) const {
  for (int k = 0; k < num_frames(); ++k) apply_state_step(step.dx[k], &at->states[k]);
  VectorFullParams d = VectorFullParams::Zero(layout_.full_dim());
  for (int i = 0; i < num_params(); ++i) d(full_index_[i]) = step.dp(i);
  apply_parameter_step(d, &at->params);
}

}  // namespace vic
