#include "estimate/batch_problem.hpp"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>

namespace vic {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Full-vector indices of the parameters the inertial terms touch: the tilt and the IMU parameters.
constexpr int kInertialFirstParam = 6;
constexpr int kInertialParams = 2 + kImuParamDim;
static_assert(kInertialFirstParam == kParamGroupOffset[static_cast<int>(ParamGroup::kGravityDirection)], "");
static_assert(kInertialFirstParam + 2 == kParamGroupOffset[static_cast<int>(ParamGroup::kTimeshift)], "");
static_assert(kInertialFirstParam + kInertialParams == kFullParamDim, "");

}  // namespace

BatchProblem::BatchProblem(const CameraModel& camera, const ImuIntegrator& imu, std::vector<BatchFrame> frames,
                           double sigma_px, unsigned estimated_groups)
    : camera_(camera), imu_(imu), frames_(std::move(frames)), sigma_px_(sigma_px), estimated_groups_(estimated_groups) {
  column_.fill(-1);
  for (int g = 0; g < kNumParamGroups; ++g) {
    if (!(estimated_groups & param_group_bit(static_cast<ParamGroup>(g)))) continue;
    for (int i = 0; i < kParamGroupDim[g]; ++i) {
      const int f = kParamGroupOffset[g] + i;
      column_[f] = static_cast<int>(full_index_.size());
      full_index_.push_back(f);
    }
  }
}

bool BatchProblem::linearize(const BatchEstimate& at, BatchLinearization* out) const {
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
  out->sum_sq_rate.setZero();
  out->sum_sq_accel.setZero();
  out->integration_s = 0.0;

  // Estimated extrinsic parameters come first in the columns, the inertial ones after them; each
  // set is contiguous.
  int num_extrinsic = 0;
  while (num_extrinsic < P && full_index_[num_extrinsic] < kInertialFirstParam) ++num_extrinsic;
  const int num_inertial = P - num_extrinsic;

  // Visual terms (Nikolic 2016 eqs. 20, 22): per frame, the 12 x 12 information of (dtheta, dp)_k
  // and the extrinsics.
  const double w_px = 1.0 / (sigma_px_ * sigma_px_);
  const BatchParameters& par = at.params;
  for (int k = 0; k < K; ++k) {
    // Sum of G^T G over the frame's corners, then mapped by the frame's T (batch_factors.hpp).
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    double sq = 0.0;
    const Eigen::Matrix3d R_B_T = at.states[k].R_T_B.transpose();
    Eigen::Matrix<double, 2, 6> G;
    Eigen::Vector2d e;
    for (const Observation& o : frames_[k].observations) {
      if (!visual_residual_factored(camera_, R_B_T, at.states[k].p_T_B, par.R_C_B, par.p_B_C, o.p_T, o.uv, &e, &G)) {
        ++out->corners_skipped;
        continue;
      }
      H.noalias() += G.transpose().lazyProduct(G);
      g.noalias() -= G.transpose() * e;
      sq += e.squaredNorm();
      out->visual_rows += 2;
    }
    const Eigen::Matrix<double, 6, 12> T = visual_frame_map(R_B_T, par.p_B_C);
    const Eigen::Matrix<double, 12, 12> A = T.transpose().lazyProduct(H.lazyProduct(T));
    const Eigen::Matrix<double, 12, 1> b = T.transpose() * g;
    out->sum_sq_px += sq;
    out->visual_cost += w_px * sq;
    eq.D[k].topLeftCorner<6, 6>() += w_px * A.topLeftCorner<6, 6>();
    eq.b_x[k].head<6>() += w_px * b.head<6>();
    for (int i = 0; i < num_extrinsic; ++i) {
      const int fi = full_index_[i];
      eq.B[k].col(i).head<6>() += w_px * A.block<6, 1>(0, 6 + fi);
      eq.b_p(i) += w_px * b(6 + fi);
      for (int j = 0; j < num_extrinsic; ++j) eq.A_pp(i, j) += w_px * A(6 + fi, 6 + full_index_[j]);
    }
  }

  // Inertial terms (Nikolic 2016 eqs. 21, 23).
  const Eigen::Vector3d g_T = par.g_T();
  const Eigen::Matrix<double, 3, 2> dg = par.d_gT_d_tilt();
  int inertial_local[kInertialParams];
  for (int j = 0; j < num_inertial; ++j) inertial_local[j] = full_index_[num_extrinsic + j] - kInertialFirstParam;
  const unsigned imu_groups = param_group_bit(ParamGroup::kGyroScaleMisalignment) |
                              param_group_bit(ParamGroup::kGyroGSensitivity) |
                              param_group_bit(ParamGroup::kAccelScaleMisalignment);
  const ImuIntegrator::Jacobians jacobians =
      (estimated_groups_ & imu_groups) ? ImuIntegrator::Jacobians::kAll : ImuIntegrator::Jacobians::kState;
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
    eq.D[k - 1].noalias() += Wp.transpose().lazyProduct(Wp);
    eq.C[k].leftCols<9>().noalias() += Wp.transpose().lazyProduct(Wc);
    eq.D[k].topLeftCorner<9, 9>().noalias() += Wc.transpose().lazyProduct(Wc);
    eq.b_x[k - 1].noalias() -= Wp.transpose() * we;
    eq.b_x[k].head<9>().noalias() -= Wc.transpose() * we;
    if (num_inertial > 0) {
      // Fixed-size products over all 27 inertial parameters, then the estimated ones scattered.
      const Eigen::Matrix<double, 15, kInertialParams> B_prev = Wp.transpose().lazyProduct(Wq_all);
      const Eigen::Matrix<double, 9, kInertialParams> B_cur = Wc.transpose().lazyProduct(Wq_all);
      const Eigen::Matrix<double, kInertialParams, kInertialParams> A_q = Wq_all.transpose().lazyProduct(Wq_all);
      const Eigen::Matrix<double, kInertialParams, 1> b_q = Wq_all.transpose() * we;
      for (int j = 0; j < num_inertial; ++j) {
        const int c = num_extrinsic + j, l = inertial_local[j];
        eq.B[k - 1].col(c) += B_prev.col(l);
        eq.B[k].col(c).head<9>() += B_cur.col(l);
        eq.b_p(c) -= b_q(l);
        for (int i = 0; i < num_inertial; ++i) eq.A_pp(num_extrinsic + i, c) += A_q(inertial_local[i], l);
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
    }
    out->inertial_cost += cost;
    out->inertial_rows += 15;
    out->sum_sq_rate += (e.segment<3>(0) / pred.dt).cwiseAbs2();
    out->sum_sq_accel += (e.segment<3>(6) / pred.dt).cwiseAbs2();
  }
  out->cost = out->visual_cost + out->inertial_cost;
  out->total_s = seconds_since(start);
  return std::isfinite(out->cost);
}

void BatchProblem::apply(const BatchStep& step, BatchEstimate* at) const {
  for (int k = 0; k < num_frames(); ++k) apply_state_step(step.dx[k], &at->states[k]);
  VectorFullParams d = VectorFullParams::Zero();
  for (int i = 0; i < num_params(); ++i) d(full_index_[i]) = step.dp(i);
  apply_parameter_step(d, &at->params);
}

}  // namespace vic
