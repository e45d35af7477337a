#include "estimate/imu_integration.hpp"

#include <Eigen/LU>
#include <algorithm>

#include "math/so3.hpp"

namespace vic {
namespace {

// Columns of the sensitivity rows: the start error state (15), the time shift, then (with the IMU
// parameters) S_g (6), T_g (9), S_a (9). Row-major so that the per-column cross products below
// run along contiguous rows.
constexpr int kColBg = 9;
constexpr int kColBa = 12;
constexpr int kColTs = 15 + kImuParamTimeshift;
constexpr int kColSg = 15 + kImuParamSg;
constexpr int kColTg = 15 + kImuParamTg;
constexpr int kColSa = 15 + kImuParamSa;
template <int N>
using Sens = Eigen::Matrix<double, 3, N, Eigen::RowMajor>;

constexpr int kSgRow[6] = {0, 1, 1, 2, 2, 2};
constexpr int kSgCol[6] = {0, 0, 1, 0, 1, 2};

// One integration node: the raw (interpolated) measurement and its derivative w.r.t. the shift.
struct RawNode {
  double t;
  Eigen::Vector3d gyro, accel;
  Eigen::Vector3d d_gyro_d_ts, d_accel_d_ts;
};

struct ModelInverse {
  Eigen::Matrix3d Sg_inv, Sa_inv, Sg_inv_Tg, Sg_inv_Tg_Sa_inv;
  explicit ModelInverse(const ImuIntrinsics& imu) {
    Sg_inv = imu.S_g.inverse();
    Sa_inv = imu.S_a.inverse();
    Sg_inv_Tg = Sg_inv * imu.T_g;
    Sg_inv_Tg_Sa_inv = Sg_inv_Tg * Sa_inv;
  }
};

// Nikolic 2016 eq. 10 solved for the specific force and the body rate.
inline void correct(const RawNode& raw, const NavState& x, const ModelInverse& m, Eigen::Vector3d* w_B,
                    Eigen::Vector3d* a_B) {
  *a_B = m.Sa_inv * (raw.accel - x.b_a);
  *w_B = m.Sg_inv * (raw.gyro - x.b_g) - m.Sg_inv_Tg * *a_B;
}

RawNode interpolate(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& gyro,
                    const std::vector<Eigen::Vector3d>& accel, int j, double at) {
  // Linear interpolation on segment [j, j + 1] (Nikolic 2016 Sec. IV-C-3); the node moves with the
  // time shift along the segment.
  const double span = t[j + 1] - t[j];
  const double s = (at - t[j]) / span;
  RawNode n;
  n.t = at;
  n.gyro = gyro[j] + s * (gyro[j + 1] - gyro[j]);
  n.accel = accel[j] + s * (accel[j + 1] - accel[j]);
  n.d_gyro_d_ts = (gyro[j + 1] - gyro[j]) / span;
  n.d_accel_d_ts = (accel[j + 1] - accel[j]) / span;
  return n;
}

// Y += s (f x X), column by column.
template <int N>
inline void add_cross(const Eigen::Vector3d& f, const Sens<N>& X, double s, Sens<N>* Y) {
  Y->row(0) += (s * f.y()) * X.row(2) - (s * f.z()) * X.row(1);
  Y->row(1) += (s * f.z()) * X.row(0) - (s * f.x()) * X.row(2);
  Y->row(2) += (s * f.x()) * X.row(1) - (s * f.y()) * X.row(0);
}

}  // namespace

void sg_entry(int i, int* row, int* col) {
  *row = kSgRow[i];
  *col = kSgCol[i];
}

ImuIntegrator::ImuIntegrator(const std::vector<ImuSample>& samples, int64_t t0_ns, const ImuNoise& noise)
    : noise_(noise) {
  const int n = static_cast<int>(samples.size());
  std::vector<double> ts(n);
  for (int i = 0; i < n; ++i) ts[i] = 1e-9 * static_cast<double>(samples[i].t_ns - t0_ns);
  t_.reserve(2 * n);
  gyro_.reserve(2 * n);
  accel_.reserve(2 * n);
  for (int i = 0; i < n; ++i) {
    t_.push_back(ts[i]);
    gyro_.push_back(samples[i].gyro);
    accel_.push_back(samples[i].accel);
    if (i + 1 == n) break;
    // The node in the middle of [t_i, t_i+1]: Lagrange polynomial through the nearest samples.
    const double tm = 0.5 * (ts[i] + ts[i + 1]);
    int lo = std::max(i - 1, 0), hi = std::min(i + 2, n - 1);
    const double h = ts[i + 1] - ts[i];
    if ((lo < i && ts[i] - ts[lo] > 2.0 * h) || (lo < i && 2.0 * (ts[i] - ts[lo]) < h) ||
        (hi > i + 1 && ts[hi] - ts[i + 1] > 2.0 * h) || (hi > i + 1 && 2.0 * (ts[hi] - ts[i + 1]) < h)) {
      lo = i;
      hi = i + 1;  // uneven spacing: the average
    }
    Eigen::Vector3d g = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    for (int j = lo; j <= hi; ++j) {
      double w = 1.0;
      for (int m = lo; m <= hi; ++m) {
        if (m != j) w *= (tm - ts[m]) / (ts[j] - ts[m]);
      }
      g += w * samples[j].gyro;
      a += w * samples[j].accel;
    }
    t_.push_back(tm);
    gyro_.push_back(g);
    accel_.push_back(a);
  }
}

ImuIntegrator::Nodes ImuIntegrator::nodes(double t_a, double t_b) const {
  const int n = num_samples();
  Nodes out;
  // Segment of t_a: t_[j] <= t_a < t_[j + 1]; of t_b: t_[j] <= t_b (both clamped to the last segment).
  out.j_a = std::clamp(static_cast<int>(std::upper_bound(t_.begin(), t_.end(), t_a) - t_.begin()) - 1, 0, n - 2);
  out.j_b = std::clamp(static_cast<int>(std::upper_bound(t_.begin(), t_.end(), t_b) - t_.begin()) - 1, 0, n - 2);
  out.first_inside = out.j_a + 1;  // t_[first_inside] > t_a
  int last_inside = out.j_b;       // a sample exactly at t_b is the end node, not inside
  if (last_inside >= out.first_inside && t_[last_inside] >= t_b) --last_inside;
  out.count = 2 + std::max(0, last_inside - out.first_inside + 1);
  return out;
}

Eigen::Vector3d ImuIntegrator::body_rate(double t, const NavState& x, const ImuIntrinsics& imu) const {
  const int n = num_samples();
  if (n < 2) return n == 1 ? Eigen::Vector3d(imu.S_g.inverse() * (gyro_[0] - x.b_g)) : Eigen::Vector3d::Zero();
  t = std::clamp(t, t_.front(), t_.back());
  const int j = std::clamp(static_cast<int>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1, 0, n - 2);
  const RawNode r = interpolate(t_, gyro_, accel_, j, t);
  Eigen::Vector3d w_B, a_B;
  correct(r, x, ModelInverse(imu), &w_B, &a_B);
  return w_B;
}

bool ImuIntegrator::integrate(double t_a, double t_b, const NavState& x_start, const ImuIntrinsics& imu,
                              const Eigen::Vector3d& g_T, Jacobians jacobians, ImuPrediction* out) const {
  if (num_samples() < 2 || !(t_a >= t_.front()) || !(t_b <= t_.back()) || !(t_a < t_b)) return false;
  switch (jacobians) {
    case Jacobians::kNone: integrate_nominal(t_a, t_b, x_start, imu, g_T, out); break;
    case Jacobians::kState: integrate_with_jacobians<false>(t_a, t_b, x_start, imu, g_T, out); break;
    case Jacobians::kAll: integrate_with_jacobians<true>(t_a, t_b, x_start, imu, g_T, out); break;
  }
  out->end.b_g = x_start.b_g;
  out->end.b_a = x_start.b_a;
  out->dt = t_b - t_a;
  return true;
}

void ImuIntegrator::integrate_nominal(double t_a, double t_b, const NavState& x_start, const ImuIntrinsics& imu,
                                      const Eigen::Vector3d& g_T, ImuPrediction* out) const {
  const ModelInverse m(imu);
  const Nodes nd = nodes(t_a, t_b);
  Eigen::Matrix3d R = x_start.R_T_B;
  Eigen::Vector3d p = x_start.p_T_B, v = x_start.v_T_B;
  RawNode r0 = interpolate(t_, gyro_, accel_, nd.j_a, t_a);
  Eigen::Vector3d w0, a0, w1, a1;
  correct(r0, x_start, m, &w0, &a0);
  double t0 = t_a;
  for (int k = 1; k < nd.count; ++k) {
    RawNode r1;
    if (k == nd.count - 1) {
      r1 = interpolate(t_, gyro_, accel_, nd.j_b, t_b);
    } else {
      const int i = nd.first_inside + k - 1;
      r1.t = t_[i];
      r1.gyro = gyro_[i];
      r1.accel = accel_[i];
    }
    correct(r1, x_start, m, &w1, &a1);
    const double h = r1.t - t0;
    const Eigen::Matrix3d R1 = R * Exp(0.5 * h * (w0 + w1));
    const Eigen::Vector3d f_sum = R * a0 + R1 * a1;
    p += h * v + (0.25 * h * h) * f_sum + (0.5 * h * h) * g_T;
    v += (0.5 * h) * f_sum + h * g_T;
    R = R1;
    t0 = r1.t;
    w0 = w1;
    a0 = a1;
  }
  out->end.R_T_B = R;
  out->end.p_T_B = p;
  out->end.v_T_B = v;
}

template <bool kImuParams>
void ImuIntegrator::integrate_with_jacobians(double t_a, double t_b, const NavState& x_start,
                                             const ImuIntrinsics& imu, const Eigen::Vector3d& g_T,
                                             ImuPrediction* out) const {
  constexpr int N = kImuParams ? 15 + kImuParamDim : 16;
  const ModelInverse m(imu);
  const Nodes nd = nodes(t_a, t_b);

  Eigen::Matrix3d R = x_start.R_T_B;
  Eigen::Vector3d p = x_start.p_T_B, v = x_start.v_T_B;
  // d(dtheta, dp, dv)_current / d(columns).
  Sens<N> X_th = Sens<N>::Zero(), X_p = Sens<N>::Zero(), X_v = Sens<N>::Zero();
  X_th.template middleCols<3>(0).setIdentity();
  X_p.template middleCols<3>(3).setIdentity();
  X_v.template middleCols<3>(6).setIdentity();
  // Q blocks (theta, p, v).
  Eigen::Matrix<double, 9, 9> Q = Eigen::Matrix<double, 9, 9>::Zero();
  const double var_w_density = noise_.gyroscope_noise_density * noise_.gyroscope_noise_density;
  const double var_a_density = noise_.accelerometer_noise_density * noise_.accelerometer_noise_density;
  // d w_B / d(b_g, b_a) and d a_B / d b_a, the same at every node.
  Eigen::Matrix<double, 3, 6> dw_db;
  dw_db.leftCols<3>() = -m.Sg_inv;
  dw_db.rightCols<3>() = m.Sg_inv_Tg_Sa_inv;

  RawNode r0 = interpolate(t_, gyro_, accel_, nd.j_a, t_a);
  Eigen::Vector3d w0, a0, w1, a1;
  correct(r0, x_start, m, &w0, &a0);
  // The shift's derivative of a node's corrected rate and force (non-zero at the two end nodes).
  Eigen::Vector3d da_ts0 = m.Sa_inv * r0.d_accel_d_ts;
  Eigen::Vector3d dw_ts0 = m.Sg_inv * r0.d_gyro_d_ts - m.Sg_inv_Tg * da_ts0;
  Eigen::Vector3d da_ts1, dw_ts1;
  for (int k = 1; k < nd.count; ++k) {
    const bool last = k == nd.count - 1;
    RawNode r1;
    if (last) {
      r1 = interpolate(t_, gyro_, accel_, nd.j_b, t_b);
      da_ts1 = m.Sa_inv * r1.d_accel_d_ts;
      dw_ts1 = m.Sg_inv * r1.d_gyro_d_ts - m.Sg_inv_Tg * da_ts1;
    } else {
      const int i = nd.first_inside + k - 1;
      r1.t = t_[i];
      r1.gyro = gyro_[i];
      r1.accel = accel_[i];
      da_ts1.setZero();
      dw_ts1.setZero();
    }
    correct(r1, x_start, m, &w1, &a1);
    const double h = r1.t - r0.t;
    // How h moves with the shift: the end nodes move with it, the samples inside do not.
    const double dh_dts = (last ? 1.0 : 0.0) - (k == 1 ? 1.0 : 0.0);

    const Eigen::Vector3d w_mid = 0.5 * (w0 + w1);
    const Eigen::Vector3d a_mid = 0.5 * (a0 + a1);
    const Eigen::Vector3d phi = h * w_mid;
    const Eigen::Matrix3d Jr_phi = Jr(phi);
    const Eigen::Matrix3d R1 = R * Exp(phi);
    const Eigen::Vector3d f0 = R * a0;
    const Eigen::Vector3d f1 = R1 * a1;
    const Eigen::Vector3d f_sum = f0 + f1;

    // Attitude: Exp(dth) R Exp(phi + dphi) = Exp(dth + K dw_mid) R1, K = R1 Jr(phi) h.
    const Eigen::Matrix3d K = R1 * Jr_phi * h;
    Sens<N> X_th1 = X_th;
    X_th1.template middleCols<6>(kColBg) += K * dw_db;
    X_th1.col(kColTs) += K * (0.5 * (dw_ts0 + dw_ts1)) + dh_dts * (R1 * (Jr_phi * w_mid));
    const Eigen::Matrix3d KS = K * m.Sg_inv;
    if constexpr (kImuParams) {
      // d(S^-1 y) / dS(r, c) = -S^-1 e_r (S^-1 y)(c), averaged over the step's two nodes.
      const Eigen::Matrix3d KT = K * m.Sg_inv_Tg_Sa_inv;
      for (int i = 0; i < 6; ++i) X_th1.col(kColSg + i) -= KS.col(kSgRow[i]) * w_mid(kSgCol[i]);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          X_th1.col(kColTg + 3 * r + c) -= KS.col(r) * a_mid(c);
          X_th1.col(kColSa + 3 * r + c) += KT.col(r) * a_mid(c);
        }
      }
    }
    // d(f0 + f1): f = R a with R = Exp(dth) R^ gives df = -[f]_x dth + R da.
    Sens<N> X_f = Sens<N>::Zero();
    add_cross<N>(f0, X_th, -1.0, &X_f);
    add_cross<N>(f1, X_th1, -1.0, &X_f);
    const Eigen::Matrix3d RS0 = R * m.Sa_inv, RS1 = R1 * m.Sa_inv;
    X_f.template middleCols<3>(kColBa) -= RS0 + RS1;
    X_f.col(kColTs) += R * da_ts0 + R1 * da_ts1;
    if constexpr (kImuParams) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) X_f.col(kColSa + 3 * r + c) -= RS0.col(r) * a0(c) + RS1.col(r) * a1(c);
      }
    }
    X_p += h * X_v + (0.25 * h * h) * X_f;
    X_v += (0.5 * h) * X_f;
    if (dh_dts != 0.0) {
      X_v.col(kColTs) += dh_dts * (0.5 * f_sum + g_T);
      X_p.col(kColTs) += dh_dts * (v + 0.5 * h * f_sum + h * g_T);
    }
    X_th = X_th1;

    // Q' = F Q F^T + G N G^T with F = I + Nf, Nf = [0 0 0; A 0 hI; B 0 0], B = -(h/2) [f_sum]_x,
    // A = (h/2) B: F Q F^T = T + (Nf T^T)^T with T = Q + Nf Q.
    const Eigen::Matrix3d Bm = -0.5 * h * skew(f_sum);
    const Eigen::Matrix3d Am = 0.5 * h * Bm;
    Eigen::Matrix<double, 9, 9> T = Q;
    T.middleRows<3>(3).noalias() += Am * Q.topRows<3>() + h * Q.bottomRows<3>();
    T.bottomRows<3>().noalias() += Bm * Q.topRows<3>();
    Q = T;
    Q.middleCols<3>(3).noalias() += T.leftCols<3>() * Am.transpose() + h * T.rightCols<3>();
    Q.rightCols<3>().noalias() += T.leftCols<3>() * Bm.transpose();
    // White noise of density sigma: variance sigma^2 / h of the step's mean rate / force. The
    // position rows are h/2 times the velocity rows.
    const Eigen::Matrix3d Gv_w = -(0.5 * h) * skew(f1) * KS;
    const Eigen::Matrix3d Gv_a = (0.5 * h) * (RS0 + RS1);
    const double qw = var_w_density / h, qa = var_a_density / h;
    const Eigen::Matrix3d N_tt = qw * KS * KS.transpose();
    const Eigen::Matrix3d N_tv = qw * KS * Gv_w.transpose();
    const Eigen::Matrix3d N_vv = qw * Gv_w * Gv_w.transpose() + qa * Gv_a * Gv_a.transpose();
    const double c = 0.5 * h;
    Q.block<3, 3>(0, 0) += N_tt;
    Q.block<3, 3>(0, 3) += c * N_tv;
    Q.block<3, 3>(0, 6) += N_tv;
    Q.block<3, 3>(3, 0) += c * N_tv.transpose();
    Q.block<3, 3>(6, 0) += N_tv.transpose();
    Q.block<3, 3>(3, 3) += (c * c) * N_vv;
    Q.block<3, 3>(3, 6) += c * N_vv;
    Q.block<3, 3>(6, 3) += c * N_vv;
    Q.block<3, 3>(6, 6) += N_vv;

    p += h * v + (0.25 * h * h) * f_sum + (0.5 * h * h) * g_T;
    v += (0.5 * h) * f_sum + h * g_T;
    R = R1;
    r0 = r1;
    w0 = w1;
    a0 = a1;
    da_ts0 = da_ts1;
    dw_ts0 = dw_ts1;
  }

  out->end.R_T_B = R;
  out->end.p_T_B = p;
  out->end.v_T_B = v;
  out->Phi_nav.block<3, 15>(0, 0) = X_th.template leftCols<15>();
  out->Phi_nav.block<3, 15>(3, 0) = X_p.template leftCols<15>();
  out->Phi_nav.block<3, 15>(6, 0) = X_v.template leftCols<15>();
  out->J_nav.setZero();
  out->J_nav.block<3, N - 15>(0, 0) = X_th.template rightCols<N - 15>();
  out->J_nav.block<3, N - 15>(3, 0) = X_p.template rightCols<N - 15>();
  out->J_nav.block<3, N - 15>(6, 0) = X_v.template rightCols<N - 15>();
  out->Q_nav = 0.5 * (Q + Q.transpose());
  const double dt = t_b - t_a;
  out->var_b_g = noise_.gyroscope_random_walk * noise_.gyroscope_random_walk * dt;
  out->var_b_a = noise_.accelerometer_random_walk * noise_.accelerometer_random_walk * dt;
}

}  // namespace vic
