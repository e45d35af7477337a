#include "estimate/ekf_init.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "estimate/imu_integration.hpp"
#include "estimate/init.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

constexpr double kTimeshiftSearchRange = 0.2;  // s, as batch-ml

Quaternion pure(const Eigen::Vector3d& v) { return Quaternion(0.0, v.x(), v.y(), v.z()); }

// Linear interpolation of the samples' accelerometer at t (s from t0); *j a search hint.
Eigen::Vector3d accel_at(const std::vector<double>& t, const std::vector<ImuSample>& imu, double s, size_t* j) {
  while (*j + 2 < t.size() && t[*j + 1] <= s) ++*j;
  while (*j > 0 && t[*j] > s) --*j;
  const double alpha = std::clamp((s - t[*j]) / (t[*j + 1] - t[*j]), 0.0, 1.0);
  return imu[*j].accel + alpha * (imu[*j + 1].accel - imu[*j].accel);
}

}  // namespace

HornResult theorem1_with_jacobians(const Eigen::Matrix3Xd& v_a, const Eigen::Matrix3Xd& v_b,
                                   std::vector<Matrix43d>* D_va, std::vector<Matrix43d>* D_vb) {
  const HornResult horn = horn_rotation(v_a, v_b);  // Theorem 1 (checks and observability)
  const Eigen::Index n = v_a.cols();
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) A -= quat_left(pure(v_a.col(i))) * quat_right(pure(v_b.col(i)));  // eq. 33
  A = 0.5 * (A + A.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(A);  // ascending
  const double lambda_1 = eig.eigenvalues()[3];
  // (lambda_1 I - A)^+ over the other three eigenvectors.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector4d x = eig.eigenvectors().col(i);
    M += x * x.transpose() / (lambda_1 - eig.eigenvalues()[i]);
  }
  // Eq. 35: D_A x = x^T (x) (lambda_1 I - A)^+, i.e. dq = M dA q, with dA = -(dv_a)_L (v_b)_R for a
  // change of v_a and dA = -(v_a)_L (dv_b)_R for a change of v_b (D_v v_L, D_v v_R pick the
  // pure quaternions of the basis vectors e_c).
  const Quaternion& q = horn.q_a_b;
  if (D_va) D_va->assign(n, Matrix43d::Zero());
  if (D_vb) D_vb->assign(n, Matrix43d::Zero());
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Matrix4d Lq = quat_left(pure(v_a.col(i)));
    const Eigen::Matrix4d Rq = quat_right(pure(v_b.col(i)));
    for (int c = 0; c < 3; ++c) {
      const Quaternion e = pure(Eigen::Vector3d::Unit(c));
      if (D_va) (*D_va)[i].col(c) = -M * (quat_left(e) * (Rq * q));
      if (D_vb) (*D_vb)[i].col(c) = -M * (Lq * (quat_right(e) * q));
    }
  }
  return horn;
}

std::vector<StaticPose> find_static_poses(const std::vector<ImuSample>& imu, int64_t t0_ns,
                                          const std::vector<EkfFrame>& frames, double timeshift) {
  std::vector<double> t(imu.size());
  for (size_t i = 0; i < imu.size(); ++i) t[i] = 1e-9 * static_cast<double>(imu[i].t_ns - t0_ns);
  struct Window {
    bool rest = false;
    Eigen::Vector3d sum_a = Eigen::Vector3d::Zero(), sum_w = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::vector<Window> w(frames.size());
  size_t lo = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const double c = frames[k].t_cam + timeshift;
    while (lo < t.size() && t[lo] < c - kStaticHalfWindowS) ++lo;
    size_t hi = lo;
    while (hi < t.size() && t[hi] <= c + kStaticHalfWindowS) ++hi;
    // The window must lie inside the recording.
    if (lo == 0 || hi == t.size() || hi - lo < 5) continue;
    Window& win = w[k];
    for (size_t i = lo; i < hi; ++i) {
      win.sum_a += imu[i].accel;
      win.sum_w += imu[i].gyro;
    }
    win.n = static_cast<int>(hi - lo);
    const Eigen::Vector3d ma = win.sum_a / win.n, mw = win.sum_w / win.n;
    win.rest = true;
    for (size_t i = lo; i < hi && win.rest; ++i) {
      win.rest = (imu[i].gyro - mw).cwiseAbs().maxCoeff() < kStaticGyroSpread &&
                 (imu[i].accel - ma).cwiseAbs().maxCoeff() < kStaticAccelSpread;
    }
  }
  std::vector<StaticPose> poses;
  for (size_t k = 0; k < frames.size();) {
    if (!w[k].rest) {
      ++k;
      continue;
    }
    size_t end = k;
    StaticPose p;
    Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sw = Eigen::Vector3d::Zero();
    while (end < frames.size() && w[end].rest) {
      sa += w[end].sum_a;
      sw += w[end].sum_w;
      p.samples += w[end].n;
      ++end;
    }
    p.frame = static_cast<int>((k + end - 1) / 2);
    p.R_T_C = frames[p.frame].R_T_C;
    p.u_a = sa / p.samples;
    p.u_w = sw / p.samples;
    poses.push_back(p);
    k = end;
  }
  return poses;
}

GravityRotation algorithm2_rotation(const std::vector<StaticPose>& poses, const Eigen::Vector3d& g_T,
                                    double accel_var) {
  const int n = static_cast<int>(poses.size());
  Eigen::Matrix3Xd g_C(3, n), g_B(3, n);
  for (int k = 0; k < n; ++k) {
    g_C.col(k) = poses[k].R_T_C.transpose() * g_T;  // Algorithm 2 step 4: g_C = R_C_T g^n
    g_B.col(k) = -poses[k].u_a;                     // g_B = -u_a
  }
  std::vector<Matrix43d> D_va, D_vb;
  const HornResult horn = theorem1_with_jacobians(g_C, g_B, nullptr, &D_vb);
  GravityRotation out;
  out.R_C_B = horn.R_a_b;
  out.residual_rms = std::sqrt(horn.cost / n);
  // Cov q = sum_k D_vb,k (accel_var / samples_k) D_vb,k^T; d in R = R^ Exp(d) is 2 vec(q^* (.) dq).
  Eigen::Matrix4d cov_q = Eigen::Matrix4d::Zero();
  for (int k = 0; k < n; ++k) cov_q += D_vb[k] * (accel_var / poses[k].samples) * D_vb[k].transpose();
  const Eigen::Matrix<double, 3, 4> G = 2.0 * quat_left(horn.q_a_b).transpose().bottomRows<3>();
  out.cov_rotation = G * cov_q * G.transpose();
  return out;
}

EkfInitialGuess ekf_initial_guess(const std::vector<ImuSample>& imu, int64_t t0_ns, const ImuNoise& noise,
                                  const std::vector<EkfFrame>& frames, bool estimate_timeshift, double timeshift,
                                  double gravity) {
  EkfInitialGuess guess;
  EkfTheta& th = guess.theta;
  const ImuIntegrator integrator(imu, t0_ns, noise);
  std::vector<double> t_cam;
  std::vector<Eigen::Matrix3d> R_T_C;
  std::vector<double> dts;
  for (size_t k = 0; k < frames.size(); ++k) {
    t_cam.push_back(frames[k].t_cam);
    R_T_C.push_back(frames[k].R_T_C);
    if (k > 0) dts.push_back(frames[k].t_cam - frames[k - 1].t_cam);
  }
  std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
  const double period = dts[dts.size() / 2];
  const std::vector<CameraRotationInterval> intervals = camera_rotation_intervals(t_cam, R_T_C, 1.5 * period);
  th.timeshift = estimate_timeshift ? vic::estimate_timeshift(integrator, intervals, kTimeshiftSearchRange).timeshift
                                    : timeshift;

  // Algorithm 2 when the data have static poses of a level target; else the rate alignment.
  const std::vector<StaticPose> poses = find_static_poses(imu, t0_ns, frames, th.timeshift);
  guess.static_poses = static_cast<int>(poses.size());
  bool have_rotation = false;
  if (poses.size() >= 2) {
    try {
      const double accel_var = noise.accelerometer_noise_density * noise.accelerometer_noise_density * noise.update_rate;
      const GravityRotation g = algorithm2_rotation(poses, Eigen::Vector3d(0.0, 0.0, -gravity), accel_var);
      if (g.residual_rms < kLevelTargetResidual) {
        th.R_C_B = g.R_C_B;
        guess.cov_rotation = g.cov_rotation;
        Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
        for (const StaticPose& p : poses) b_g += p.u_w / static_cast<double>(poses.size());
        th.b_g = b_g;
        guess.rotation_method = "algorithm-2";
        have_rotation = true;
      }
    } catch (const Error& e) {
      if (e.status() != VIC_ERROR_NOT_OBSERVABLE) throw;
    }
  }
  if (!have_rotation) {
    const RotationEstimate rot = estimate_rotation(integrator, intervals, th.timeshift);
    th.R_C_B = rot.R_C_B;
    th.b_g = rot.b_g;
    guess.rotation_method = "rate-alignment";
  }

  // g_T = -mean of the specific force in T over the frames (b_a = 0, p_B_C = 0).
  std::vector<double> t(imu.size());
  for (size_t i = 0; i < imu.size(); ++i) t[i] = 1e-9 * static_cast<double>(imu[i].t_ns - t0_ns);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  size_t j = 0;
  for (const EkfFrame& f : frames) {
    const double s = f.t_cam + th.timeshift;
    if (s < t.front() || s > t.back()) continue;
    sum += f.R_T_C * th.R_C_B * accel_at(t, imu, s, &j);
    ++count;
  }
  th.g_T = count > 0 ? Eigen::Vector3d(-sum / count) : Eigen::Vector3d(0.0, 0.0, -gravity);
  return guess;
}

}  // namespace vic
