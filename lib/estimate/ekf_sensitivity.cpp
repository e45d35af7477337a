// EkfPredictor::run_sensitivity: the EKF of ekf_filter.hpp with its recursion differentiated with
// respect to theta alongside it (sensitivity propagation), giving D_theta eps of Hol 2010 eq. 30
// in one pass instead of one filter run per parameter.
//
// Carried per parameter j: X_j = d x^ / d theta_j of the nominal state in the error coordinates
// (dp, dv, dtheta; attitude on the left, R_T_B = Exp(dtheta) R^), dP_j = d P / d theta_j, and within
// a frame's update dDx_j = d dx / d theta_j. Every quantity of the recursion is a function of
// (x^, P, theta); its total derivative is taken, the nominal state's change included.
//
// Time update (ekf_filter.hpp's step, Hol 2010 eq. 15, 17, 22) with f_B, w_B perturbed by df, dw (the
// biases, S_a, S_g, T_g, and the time shift through the input's slope) and h by dh (time shift only:
// the steps that start or end at a frame instant stretch):
//   d(h w) = h dw + w dh,  dtheta_half = dtheta + R_half Jr(h w / 2) d(h w) / 2,
//   df_T = -[f_T]x dtheta_half + R_half df,  da_T = df_T + dg_T,
//   dp' = dp + h dv + v dh + h^2/2 da_T + h dh a_T,  dv' = dv + h da_T + a_T dh,
//   dtheta' = dtheta + R' Jr(h w) d(h w),
//   dP' = F dP F^T + dF P F^T + F P dF^T + dQ, dF from dh and df_T, dQ from dh.
// Measurement update (eq. 18, 23, 29), per corner p_C = R_C_B (R_T_B^T (p_T - p_T_B) - p_B_C):
//   dp_C = -R_C_T dp + R_C_T [d_T]x dtheta - R_C_B [p_B - p_B_C]x d_rot - R_C_B dp_B_C,
//   d uv = J dp_C,  dH from dJ = sum_k (dJ / dp_C,k) dp_C,k and d(R_C_T), d(d_T),
// with dJ / dp_C,k by central differences of the camera model's analytic J (the camera models
// give no second derivatives), and per scalar row with e, s, Ph as in ekf_filter.cpp:
//   de = -d uv_i - dh^T dx - h^T d dx,  ds = 2 dh^T P h + h^T dP h,
//   d eps = de / sqrt(s) - e ds / (2 s^3/2),
//   d dx += dPh e / s + Ph (de / s - e ds / s^2),  dPh = dP h + P dh,
//   dP -= (dPh Ph^T + Ph dPh^T) / s - Ph Ph^T ds / s^2.
// At the frame's end: X_p += d dx_p, X_v += d dx_v, X_theta = Exp(dx_theta) X_theta + Jl(dx_theta)
// d dx_theta. The initial state (ekf_filter.hpp) depends on R_C_B and p_B_C only; P_0 on nothing.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "estimate/ekf_filter.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

// Relative step of the central differences of the camera Jacobian.
constexpr double kCameraHessianStep = 1e-5;

using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix9Xd = Eigen::Matrix<double, 9, Eigen::Dynamic>;

// d f_B, d w_B (3 x dim) of the step's input for every parameter: f_B = S_a^-1 (u_a - b_a),
// w_B = S_g^-1 (u_w - T_g f_B - b_g); du_a, du_w: the inputs' change per unit time shift.
void input_derivatives(const EkfLayout& L, const Eigen::Matrix3d& Sa_inv, const Eigen::Matrix3d& Sg_inv,
                       const Eigen::Matrix3d& T_g, const Eigen::Vector3d& f_B, const Eigen::Vector3d& w_B,
                       const Eigen::Vector3d& du_a, const Eigen::Vector3d& du_w, Matrix3Xd* Df, Matrix3Xd* Dw) {
  Df->setZero();
  Dw->setZero();
  if (L.accel_bias >= 0) Df->middleCols<3>(L.accel_bias) = -Sa_inv;
  for (int i = 0; L.S_a >= 0 && i < 9; ++i) Df->col(L.S_a + i) = -Sa_inv.col(i / 3) * f_B(i % 3);
  if (L.timeshift >= 0) {
    Df->col(L.timeshift) = Sa_inv * du_a;
    Dw->col(L.timeshift) = du_w;
  }
  // w_B through f_B: -S_g^-1 T_g df; then the direct terms.
  *Dw -= T_g * *Df;
  *Dw = Sg_inv * *Dw;
  if (L.gyro_bias >= 0) Dw->middleCols<3>(L.gyro_bias) -= Sg_inv;
  for (int i = 0; L.T_g >= 0 && i < 9; ++i) Dw->col(L.T_g + i) -= Sg_inv.col(i / 3) * f_B(i % 3);
  for (int i = 0; L.S_g >= 0 && i < 6; ++i) {
    int r, c;
    ekf_lower_entry(i, &r, &c);
    Dw->col(L.S_g + i) -= Sg_inv.col(r) * w_B(c);
  }
}

}  // namespace

bool EkfPredictor::run_sensitivity(const EkfTheta& theta, const EkfLayout& L, int frame_end, double* eps,
                                   Eigen::MatrixXd* J_out, EkfRunInfo* info) const {
  const int n = L.dim;
  Eigen::MatrixXd& Jm = *J_out;
  Jm.resize(row_offset_[frame_end], n);
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Sa_inv = theta.imu.S_a.inverse(), Sg_inv = theta.imu.S_g.inverse();

  // The initial state and its sensitivity (ekf_filter.hpp: frames 0, 1, 2's body poses).
  EkfState x = initial_state(theta);
  Matrix9Xd X = Matrix9Xd::Zero(9, n);
  {
    const double t0 = frames_[0].t_cam, t1 = frames_[1].t_cam, t2 = frames_[2].t_cam;
    const double c[3] = {(2.0 * t0 - t1 - t2) / ((t0 - t1) * (t0 - t2)), (t0 - t2) / ((t1 - t0) * (t1 - t2)),
                         (t0 - t1) / ((t2 - t0) * (t2 - t1))};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d R_T_B = frames_[k].R_T_C * theta.R_C_B;
      // p_T_B = p_T_C - R_T_C R_C_B Exp(d) p_B_C: dp = R_T_B [p_B_C]x d; dp = -R_T_B dp_B_C.
      Eigen::Matrix3d dp_drot = R_T_B * skew(theta.p_B_C), dp_dtrans = -R_T_B;
      if (L.rotation >= 0) {
        X.block<3, 3>(3, L.rotation) += c[k] * dp_drot;
        if (k == 0) {
          X.block<3, 3>(0, L.rotation) = dp_drot;
          X.block<3, 3>(6, L.rotation) = R_T_B;  // R_T_C R_C_B Exp(d) = Exp(R_T_B d) R_T_B
        }
      }
      if (L.translation >= 0) {
        X.block<3, 3>(3, L.translation) += c[k] * dp_dtrans;
        if (k == 0) X.block<3, 3>(0, L.translation) = dp_dtrans;
      }
    }
  }
  Vector9d p0;
  p0 << Eigen::Vector3d::Constant(kInitSigmaPosition * kInitSigmaPosition),
      Eigen::Vector3d::Constant(kInitSigmaVelocity * kInitSigmaVelocity),
      Eigen::Vector3d::Constant(kInitSigmaAttitude * kInitSigmaAttitude);
  Matrix9d P = p0.asDiagonal();
  std::vector<Matrix9d> dP(n, Matrix9d::Zero());
  const double r = sigma_px_ * sigma_px_;
  double t = frames_[0].t_cam + theta.timeshift;
  if (t < t_.front() || t > t_.back()) return false;
  int segment = 0;
  EkfRunInfo local;

  // Work space, sized once.
  Matrix3Xd Df(3, n), Dw(3, n), Dhw(3, n), Dth_half(3, n), DfT(3, n), DaT(3, n), Dp_C(3, n);
  Matrix3Xd dA_p(3, n), dA_th(3, n);
  Eigen::Matrix<double, 2, Eigen::Dynamic> Duv(2, n);
  Matrix9Xd DX(9, n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> dH[2] = {Eigen::Matrix<double, 6, Eigen::Dynamic>(6, n),
                                                   Eigen::Matrix<double, 6, Eigen::Dynamic>(6, n)};
  Eigen::RowVectorXd Da(n);
  Matrix9d F, Q, M;
  const int nodes = static_cast<int>(t_.size());

  for (int k = 0; k < frame_end; ++k) {
    const EkfFrame& f = frames_[k];
    const double t_k = f.t_cam + theta.timeshift;
    if (t_k > t_.back()) return false;

    // Time update from t to t_k: EkfPredictor::propagate's steps, each differentiated.
    {
      int j = std::clamp(segment, 0, nodes - 2);
      while (j > 0 && t_[j] > t) --j;
      double a = t;
      while (a < t_k) {
        while (j + 2 < nodes && t_[j + 1] <= a) ++j;
        const bool b_is_frame = t_k <= t_[j + 1];
        const double b = std::min(t_k, t_[j + 1]);
        if (!(b > a)) break;
        const bool a_is_frame = a == t;  // the frame instants move with the time shift, the nodes do not
        const double h = b - a;
        const double seg = t_[j + 1] - t_[j];
        const double alpha = (0.5 * (a + b) - t_[j]) / seg;
        const Eigen::Vector3d u_w = gyro_[j] + alpha * (gyro_[j + 1] - gyro_[j]);
        const Eigen::Vector3d u_a = accel_[j] + alpha * (accel_[j + 1] - accel_[j]);
        const double dh = (b_is_frame ? 1.0 : 0.0) - (a_is_frame ? 1.0 : 0.0);
        const double dmid = 0.5 * ((b_is_frame ? 1.0 : 0.0) + (a_is_frame ? 1.0 : 0.0));
        const Eigen::Vector3d du_w = (dmid / seg) * (gyro_[j + 1] - gyro_[j]);
        const Eigen::Vector3d du_a = (dmid / seg) * (accel_[j + 1] - accel_[j]);

        const Eigen::Vector3d f_B = Sa_inv * (u_a - theta.b_a);
        const Eigen::Vector3d w_B = Sg_inv * (u_w - theta.imu.T_g * f_B - theta.b_g);
        input_derivatives(L, Sa_inv, Sg_inv, theta.imu.T_g, f_B, w_B, du_a, du_w, &Df, &Dw);
        const Eigen::Vector3d phi = 0.5 * h * w_B;
        const Eigen::Matrix3d R_half = x.R_T_B * Exp(phi);
        const Eigen::Vector3d f_T = R_half * f_B;
        const Eigen::Vector3d a_T = f_T + theta.g_T;
        EkfState x_next = x;
        ekf_time_step(theta, u_w, u_a, h, q_g_, q_a_, &x_next, &F, &Q);

        // The nominal state's sensitivity.
        Dhw = h * Dw;
        if (L.timeshift >= 0) Dhw.col(L.timeshift) += dh * w_B;
        Dth_half = X.bottomRows<3>() + (0.5 * R_half * Jr(phi)) * Dhw;
        DfT = -skew(f_T) * Dth_half + R_half * Df;
        DaT = DfT;
        if (L.gravity >= 0) DaT.middleCols<3>(L.gravity) += I3;
        X.topRows<3>() += h * X.middleRows<3>(3) + (0.5 * h * h) * DaT;
        X.middleRows<3>(3) += h * DaT;
        if (L.timeshift >= 0) {
          X.block<3, 1>(0, L.timeshift) += dh * (x.v_T_B + h * a_T);
          X.block<3, 1>(3, L.timeshift) += dh * a_T;
        }
        X.bottomRows<3>() += (x_next.R_T_B * Jr(2.0 * phi)) * Dhw;

        // dP' = F dP F^T + dF P F^T + F P dF^T + dQ, with M = P F^T (P before the step).
        M = P * F.transpose();
        const Eigen::Matrix3d fx = skew(f_T);
        for (int c = 0; c < n; ++c) {
          const double dh_c = c == L.timeshift ? dh : 0.0;
          const Eigen::Matrix3d dfx = skew(DfT.col(c));
          const Eigen::Matrix3d dF_pth = -(h * dh_c) * fx - (0.5 * h * h) * dfx;
          const Eigen::Matrix3d dF_vth = -dh_c * fx - h * dfx;
          Matrix9d dFM = Matrix9d::Zero();  // dF M: dF's rows p and v only
          dFM.topRows<3>() = dF_pth * M.bottomRows<3>();
          if (dh_c != 0.0) dFM.topRows<3>() += dh_c * M.middleRows<3>(3);
          dFM.middleRows<3>(3) = dF_vth * M.bottomRows<3>();
          Matrix9d dQ = Matrix9d::Zero();
          if (dh_c != 0.0) {
            dQ.block<3, 3>(0, 0) = (q_a_ * h * h * dh_c) * I3;
            dQ.block<3, 3>(0, 3) = dQ.block<3, 3>(3, 0) = (q_a_ * h * dh_c) * I3;
            dQ.block<3, 3>(3, 3) = (q_a_ * dh_c) * I3;
            dQ.block<3, 3>(6, 6) = (q_g_ * dh_c) * I3;
          }
          ekf_propagate_covariance(F, dQ, &dP[c]);
          dP[c] += dFM + dFM.transpose();
        }
        ekf_propagate_covariance(F, Q, &P);
        x = x_next;
        a = b;
      }
      segment = j;
    }
    t = t_k;

    // Measurement update, one scalar row at a time (ekf_filter.cpp), differentiated.
    Vector9d dx = Vector9d::Zero();
    DX.setZero();
    double* e_out = eps + row_offset_[k];
    int row_index = row_offset_[k];
    Eigen::Vector2d uv;
    Matrix29d H;
    const Eigen::Matrix3d R_C_T = theta.R_C_B * x.R_T_B.transpose();
    for (const Observation& o : f.observations) {
      if (!ekf_predict_corner(camera_, x, theta.R_C_B, theta.p_B_C, o.p_T, &uv, &H)) {
        e_out[0] = e_out[1] = 0.0;
        e_out += 2;
        Jm.row(row_index++).setZero();
        Jm.row(row_index++).setZero();
        ++local.rejected_corners;
        continue;
      }
      // dp_C (3 x n), the camera Jacobian J and its derivatives along p_C.
      const Eigen::Vector3d d_T = o.p_T - x.p_T_B;
      const Eigen::Vector3d p_B = x.R_T_B.transpose() * d_T;
      const Eigen::Vector3d p_C = R_C_T * d_T - theta.R_C_B * theta.p_B_C;  // as ekf_predict_corner
      Matrix23d Jc, dJ[3];
      Eigen::Vector2d uv_unused;
      camera_.project(p_C, &uv_unused, &Jc);
      const double step = kCameraHessianStep * std::max(p_C.norm(), 1e-3);
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d pp = p_C, pm = p_C;
        pp(i) += step;
        pm(i) -= step;
        Matrix23d Jp, Jn;
        camera_.project(pp, &uv_unused, &Jp);
        camera_.project(pm, &uv_unused, &Jn);
        dJ[i] = (Jp - Jn) / (2.0 * step);
      }
      const Eigen::Matrix3d dT_x = skew(d_T);
      Dp_C = -R_C_T * X.topRows<3>() + (R_C_T * dT_x) * X.bottomRows<3>();
      if (L.rotation >= 0) Dp_C.middleCols<3>(L.rotation) -= theta.R_C_B * skew(p_B - theta.p_B_C);
      if (L.translation >= 0) Dp_C.middleCols<3>(L.translation) -= theta.R_C_B;
      Duv = Jc * Dp_C;
      // H = [-A, 0, A [d_T]x] with A = J R_C_T: dA = dJ R_C_T + J dR_C_T, with dR_C_T = -R_C_T
      // [dtheta]x from the state and R_C_B [d]x R_T_B^T from the extrinsic rotation.
      const Matrix23d A = Jc * R_C_T;
      for (int c = 0; c < n; ++c) {
        Matrix23d dA = (dJ[0] * Dp_C(0, c) + dJ[1] * Dp_C(1, c) + dJ[2] * Dp_C(2, c)) * R_C_T -
                       A * skew(X.block<3, 1>(6, c));
        if (L.rotation >= 0 && c >= L.rotation && c < L.rotation + 3) {
          dA += Jc * theta.R_C_B * skew(I3.col(c - L.rotation)) * x.R_T_B.transpose();
        }
        const Matrix23d dH_th = dA * dT_x - A * skew(X.block<3, 1>(0, c));
        for (int row = 0; row < 2; ++row) {
          dH[row].block<3, 1>(0, c) = -dA.row(row).transpose();
          dH[row].block<3, 1>(3, c) = dH_th.row(row).transpose();
        }
      }
      for (int row = 0; row < 2; ++row) {
        const Eigen::Vector3d h_p = H.block<1, 3>(row, 0).transpose(), h_th = H.block<1, 3>(row, 6).transpose();
        const double innovation_prior = o.uv(row) - uv(row);
        local.sum_sq_px += innovation_prior * innovation_prior;
        const double e = innovation_prior - h_p.dot(dx.head<3>()) - h_th.dot(dx.tail<3>());
        const Vector9d Ph = P.leftCols<3>() * h_p + P.rightCols<3>() * h_th;
        const double s = h_p.dot(Ph.head<3>()) + h_th.dot(Ph.tail<3>()) + r;
        if (!(s > 0.0)) return false;
        const double sqrt_s = std::sqrt(s);
        *e_out++ = e / sqrt_s;
        const Matrix9d PhPh = Ph * Ph.transpose();
        for (int c = 0; c < n; ++c) {
          const Eigen::Vector3d dh_p = dH[row].block<3, 1>(0, c), dh_th = dH[row].block<3, 1>(3, c);
          const Vector9d G = dP[c].leftCols<3>() * h_p + dP[c].rightCols<3>() * h_th;  // dP h
          const Vector9d dPh = G + P.leftCols<3>() * dh_p + P.rightCols<3>() * dh_th;
          const double ds = 2.0 * (dh_p.dot(Ph.head<3>()) + dh_th.dot(Ph.tail<3>())) + h_p.dot(G.head<3>()) +
                            h_th.dot(G.tail<3>());
          const double de = -Duv(row, c) - dh_p.dot(dx.head<3>()) - dh_th.dot(dx.tail<3>()) -
                            h_p.dot(DX.block<3, 1>(0, c)) - h_th.dot(DX.block<3, 1>(6, c));
          Jm(row_index, c) = de / sqrt_s - 0.5 * e * ds / (s * sqrt_s);
          DX.col(c) += dPh * (e / s) + Ph * (de / s - e * ds / (s * s));
          dP[c].noalias() -= (dPh * Ph.transpose() + Ph * dPh.transpose()) / s;
          dP[c] += PhPh * (ds / (s * s));
        }
        ++row_index;
        dx += Ph * (e / s);                        // as ekf_filter.cpp, bit for bit
        P.noalias() -= Ph * (Ph.transpose() / s);
      }
    }
    x.p_T_B += dx.head<3>();
    x.v_T_B += dx.segment<3>(3);
    const Eigen::Matrix3d dR = Exp(dx.tail<3>());
    x.R_T_B = dR * x.R_T_B;
    X.topRows<6>() += DX.topRows<6>();
    X.bottomRows<3>() = dR * X.bottomRows<3>() + Jl(dx.tail<3>()) * DX.bottomRows<3>();
    P = 0.5 * (P + P.transpose());
    for (Matrix9d& d : dP) d = 0.5 * (d + d.transpose());
    if (!x.p_T_B.allFinite() || !P.allFinite()) return false;
  }
  if (info) *info = local;
  return true;
}

}  // namespace vic
