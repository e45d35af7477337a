#include "estimate/ekf_filter.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "estimate/imu_integration.hpp"
#include "math/so3.hpp"

namespace vic {

bool ekf_predict_corner(const CameraModel& camera, const EkfState& x, const Eigen::Matrix3d& R_C_B,
                        const Eigen::Vector3d& p_B_C, const Eigen::Vector3d& p_T, Eigen::Vector2d* uv,
                        Matrix29d* H) {
  const Eigen::Vector3d d_T = p_T - x.p_T_B;
  const Eigen::Matrix3d R_C_T = R_C_B * x.R_T_B.transpose();
  const Eigen::Vector3d p_C = R_C_T * d_T - R_C_B * p_B_C;  // Hol 2010 eq. 18
  Matrix23d J;
  if (!camera.project(p_C, uv, H ? &J : nullptr)) return false;  // Hol 2010 eq. 14
  if (H) {
    // R_T_B = Exp(dtheta) R^: R_T_B^T d = R^^T (I - [dtheta]x) d = R^^T d + R^^T [d]x dtheta.
    const Matrix23d J_T = J * R_C_T;
    H->leftCols<3>() = -J_T;
    H->middleCols<3>(3).setZero();
    H->rightCols<3>() = J_T * skew(d_T);
  }
  return true;
}

void ekf_time_step(const EkfTheta& theta, const Eigen::Vector3d& u_w, const Eigen::Vector3d& u_a, double h,
                   double q_g, double q_a, EkfState* x, Matrix9d* F, Matrix9d* Q) {
  // Hol 2010 eq. 17 with the IMU model of the conventions inverted for the body's rate and force.
  const Eigen::Vector3d f_B = theta.imu.S_a.inverse() * (u_a - theta.b_a);
  const Eigen::Vector3d w_B = theta.imu.S_g.inverse() * (u_w - theta.imu.T_g * f_B - theta.b_g);
  // Hol 2010 eq. 15 at the step's midpoint.
  const Eigen::Matrix3d dR_half = Exp(0.5 * h * w_B);
  const Eigen::Matrix3d R_half = x->R_T_B * dR_half;
  const Eigen::Vector3d f_T = R_half * f_B;
  const Eigen::Vector3d a_T = f_T + theta.g_T;
  x->p_T_B += h * x->v_T_B + 0.5 * h * h * a_T;
  x->v_T_B += h * a_T;
  x->R_T_B = R_half * dR_half;
  if (F) {
    const Eigen::Matrix3d f_x = skew(f_T);
    F->setIdentity();
    F->block<3, 3>(0, 3) = h * Eigen::Matrix3d::Identity();
    F->block<3, 3>(0, 6) = -0.5 * h * h * f_x;
    F->block<3, 3>(3, 6) = -h * f_x;
  }
  if (Q) {
    Q->setZero();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    Q->block<3, 3>(0, 0) = (q_a * h * h * h / 3.0) * I;
    Q->block<3, 3>(0, 3) = (q_a * h * h / 2.0) * I;
    Q->block<3, 3>(3, 0) = (q_a * h * h / 2.0) * I;
    Q->block<3, 3>(3, 3) = (q_a * h) * I;
    Q->block<3, 3>(6, 6) = (q_g * h) * I;
  }
}

EkfPredictor::EkfPredictor(const CameraModel& camera, const std::vector<ImuSample>& samples, int64_t t0_ns,
                           const ImuNoise& noise, std::vector<EkfFrame> frames, double sigma_px)
    : camera_(camera),
      q_g_(noise.gyroscope_noise_density * noise.gyroscope_noise_density),
      q_a_(noise.accelerometer_noise_density * noise.accelerometer_noise_density),
      frames_(std::move(frames)),
      sigma_px_(sigma_px) {
  if (samples.size() < 2) throw Error(VIC_ERROR_BAD_INPUT, "ekf-pem: fewer than two IMU samples");
  if (frames_.size() < 3) throw Error(VIC_ERROR_BAD_INPUT, "ekf-pem: fewer than three frames");
  // The samples refined once with a node midway between neighbours (the batch-ml integrator's
  // cubic refinement), so the time update steps at half the sample period.
  const ImuIntegrator refined(samples, t0_ns, noise);
  const int n = refined.num_samples();
  t_.reserve(n);
  gyro_.reserve(n);
  accel_.reserve(n);
  for (int i = 0; i < n; ++i) {
    t_.push_back(refined.time(i));
    gyro_.push_back(refined.gyro(i));
    accel_.push_back(refined.accel(i));
  }
  row_offset_.resize(frames_.size() + 1);
  row_offset_[0] = 0;
  for (size_t k = 0; k < frames_.size(); ++k) {
    row_offset_[k + 1] = row_offset_[k] + 2 * static_cast<int>(frames_[k].observations.size());
  }
}

EkfState EkfPredictor::initial_state(const EkfTheta& theta) const {
  EkfState body[3];
  for (int k = 0; k < 3; ++k) {
    body[k].R_T_B = frames_[k].R_T_C * theta.R_C_B;
    body[k].p_T_B = frames_[k].p_T_C - body[k].R_T_B * theta.p_B_C;
  }
  // The derivative at t0 of the quadratic through the three body positions.
  const double t0 = frames_[0].t_cam, t1 = frames_[1].t_cam, t2 = frames_[2].t_cam;
  EkfState x = body[0];
  x.v_T_B = body[0].p_T_B * ((2.0 * t0 - t1 - t2) / ((t0 - t1) * (t0 - t2))) +
            body[1].p_T_B * ((t0 - t2) / ((t1 - t0) * (t1 - t2))) +
            body[2].p_T_B * ((t0 - t1) / ((t2 - t0) * (t2 - t1)));
  return x;
}

void ekf_lower_entry(int i, int* r, int* c) {
  static const int rows[6] = {0, 1, 1, 2, 2, 2}, cols[6] = {0, 0, 1, 0, 1, 2};
  *r = rows[i];
  *c = cols[i];
}

EkfTheta ekf_apply_step(const EkfTheta& th, const EkfLayout& L, const Eigen::VectorXd& d) {
  EkfTheta out = th;
  if (L.rotation >= 0) out.R_C_B = th.R_C_B * Exp(d.segment<3>(L.rotation));
  if (L.translation >= 0) out.p_B_C += d.segment<3>(L.translation);
  if (L.gyro_bias >= 0) out.b_g += d.segment<3>(L.gyro_bias);
  if (L.accel_bias >= 0) out.b_a += d.segment<3>(L.accel_bias);
  if (L.gravity >= 0) out.g_T += d.segment<3>(L.gravity);
  if (L.timeshift >= 0) out.timeshift += d(L.timeshift);
  for (int i = 0; L.S_g >= 0 && i < 6; ++i) {
    int r, c;
    ekf_lower_entry(i, &r, &c);
    out.imu.S_g(r, c) += d(L.S_g + i);
  }
  for (int i = 0; L.T_g >= 0 && i < 9; ++i) out.imu.T_g(i / 3, i % 3) += d(L.T_g + i);
  for (int i = 0; L.S_a >= 0 && i < 9; ++i) out.imu.S_a(i / 3, i % 3) += d(L.S_a + i);
  return out;
}

// In 3x3 blocks (p, v, theta): F = [I hI (h/2) B; 0 I B; 0 0 I] with B = F's (v, theta) block (the
// generic 9x9 product is 4x slower).
void ekf_propagate_covariance(const Matrix9d& F, const Matrix9d& Q, Matrix9d* P) {
  const double h = F(0, 3);
  const Eigen::Matrix3d B = F.block<3, 3>(3, 6);
  Matrix9d Y;  // F P
  const Eigen::Matrix<double, 3, 9> BP = B * P->bottomRows<3>();
  Y.topRows<3>() = P->topRows<3>() + h * P->middleRows<3>(3) + (0.5 * h) * BP;
  Y.middleRows<3>(3) = P->middleRows<3>(3) + BP;
  Y.bottomRows<3>() = P->bottomRows<3>();
  const Eigen::Matrix<double, 9, 3> YB = Y.rightCols<3>() * B.transpose();
  P->leftCols<3>() = Y.leftCols<3>() + h * Y.middleCols<3>(3) + (0.5 * h) * YB;
  P->middleCols<3>(3) = Y.middleCols<3>(3) + YB;
  P->rightCols<3>() = Y.rightCols<3>();
  *P += Q;
}

void EkfPredictor::propagate(const EkfTheta& theta, double t_a, double t_b, int* segment, EkfState* x,
                             Matrix9d* P) const {
  const int n = static_cast<int>(t_.size());
  int j = std::clamp(*segment, 0, n - 2);
  while (j > 0 && t_[j] > t_a) --j;
  Matrix9d F, Q;
  double a = t_a;
  while (a < t_b) {
    while (j + 2 < n && t_[j + 1] <= a) ++j;
    const double b = std::min(t_b, t_[j + 1]);
    if (!(b > a)) break;
    const double alpha = (0.5 * (a + b) - t_[j]) / (t_[j + 1] - t_[j]);
    const Eigen::Vector3d u_w = gyro_[j] + alpha * (gyro_[j + 1] - gyro_[j]);
    const Eigen::Vector3d u_a = accel_[j] + alpha * (accel_[j + 1] - accel_[j]);
    ekf_time_step(theta, u_w, u_a, b - a, q_g_, q_a_, x, &F, &Q);
    ekf_propagate_covariance(F, Q, P);
    a = b;
  }
  *segment = j;
}

bool EkfPredictor::run(const EkfTheta& theta, int frame_end, double* eps, EkfRunInfo* info, double* log_s) const {
  EkfState x = initial_state(theta);
  Vector9d p0;
  p0 << Eigen::Vector3d::Constant(kInitSigmaPosition * kInitSigmaPosition),
      Eigen::Vector3d::Constant(kInitSigmaVelocity * kInitSigmaVelocity),
      Eigen::Vector3d::Constant(kInitSigmaAttitude * kInitSigmaAttitude);
  Matrix9d P = p0.asDiagonal();
  const double r = sigma_px_ * sigma_px_;
  double t = frames_[0].t_cam + theta.timeshift;
  if (t < t_.front() || t > t_.back()) return false;
  int segment = 0;
  EkfRunInfo local;
  Eigen::Vector2d uv;
  Matrix29d H;
  for (int k = 0; k < frame_end; ++k) {
    const EkfFrame& f = frames_[k];
    const double t_k = f.t_cam + theta.timeshift;
    if (t_k > t_.back()) return false;
    propagate(theta, t, t_k, &segment, &x, &P);  // Hol 2010 eq. 22
    t = t_k;
    // Hol 2010 eq. 23, one scalar row at a time, linearised at the prior x (see the header).
    Vector9d dx = Vector9d::Zero();
    double* e_out = eps + row_offset_[k];
    for (const Observation& o : f.observations) {
      if (!ekf_predict_corner(camera_, x, theta.R_C_B, theta.p_B_C, o.p_T, &uv, &H)) {
        if (log_s) log_s[e_out - eps] = log_s[e_out - eps + 1] = 0.0;
        e_out[0] = e_out[1] = 0.0;
        e_out += 2;
        ++local.rejected_corners;
        continue;
      }
      for (int row = 0; row < 2; ++row) {
        // H's velocity block is zero: P h from the position and attitude columns only.
        const Eigen::Vector3d h_p = H.block<1, 3>(row, 0).transpose(), h_th = H.block<1, 3>(row, 6).transpose();
        const double innovation_prior = o.uv(row) - uv(row);
        local.sum_sq_px += innovation_prior * innovation_prior;
        const double e = innovation_prior - h_p.dot(dx.head<3>()) - h_th.dot(dx.tail<3>());
        const Vector9d Ph = P.leftCols<3>() * h_p + P.rightCols<3>() * h_th;
        const double s = h_p.dot(Ph.head<3>()) + h_th.dot(Ph.tail<3>()) + r;  // Hol 2010 eq. 23c, one row
        if (!(s > 0.0)) return false;
        if (log_s) log_s[e_out - eps] = std::log(s);
        *e_out++ = e / std::sqrt(s);  // Hol 2010 eq. 29: a row of L^-1 eps_t
        dx += Ph * (e / s);                  // eq. 23a, d
        P.noalias() -= Ph * (Ph.transpose() / s);  // eq. 23b
      }
    }
    x.p_T_B += dx.head<3>();
    x.v_T_B += dx.segment<3>(3);
    x.R_T_B = Exp(dx.tail<3>()) * x.R_T_B;
    P = 0.5 * (P + P.transpose());
    if (!x.p_T_B.allFinite() || !P.allFinite()) return false;
  }
  if (info) *info = local;
  return true;
}

}  // namespace vic
