// The simulator's kinematics: strapdown integration of its own noise-free IMU samples (the IMU model
// inverted with the true S_g, T_g, S_a and biases) from the true initial state reproduces its
// ground-truth poses to 1e-6 rad and 1e-5 m over 10 s.
//
// The integrator is classical RK4 on (q_W_B, p_W_B, v_W_B) (Nikolic 2016 eq. 12) with step 2 / rate,
// so that its stages at t, t + 1/rate and t + 2/rate fall on samples and need no interpolation.
// Its global error is O(step^4). The test samples at 1000 Hz (step 2 ms), where the integrator's own
// error (measured: ~5e-12 rad, ~1e-9 m with the default motion, |w| up to ~2 rad/s) is far below the
// bound, so what the test sees is the simulator's kinematics. (At the default 200 Hz, step 10 ms, the
// integrator alone leaves ~3e-9 rad and ~5e-7 m.)
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "sim/simulator.hpp"

namespace vic {
namespace {

struct NavState {
  Eigen::Vector4d q;  // Hamilton [w, x, y, z] of R_W_B
  Eigen::Vector3d p, v;
};

struct NavDerivative {
  Eigen::Vector4d dq;
  Eigen::Vector3d dp, dv;
};

Eigen::Matrix3d rotation(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// Nikolic 2016 eq. 12: q' = 1/2 q (.) (0, w_B), p' = v, v' = R_W_B a_B + g_W.
NavDerivative derivative(const NavState& x, const Eigen::Vector3d& w_B, const Eigen::Vector3d& a_B,
                         const Eigen::Vector3d& g_W) {
  const double w = x.q[0];
  const Eigen::Vector3d u = x.q.tail<3>();
  NavDerivative d;
  d.dq[0] = -0.5 * u.dot(w_B);
  d.dq.tail<3>() = 0.5 * (w * w_B + u.cross(w_B));
  d.dp = x.v;
  d.dv = rotation(x.q) * a_B + g_W;
  return d;
}

NavState add(const NavState& x, const NavDerivative& d, double h) {
  return NavState{x.q + h * d.dq, x.p + h * d.dp, x.v + h * d.dv};
}

TEST(SimKinematics, IntegratingNoiseFreeImuReproducesPoses) {
  SimConfig config;
  config.duration_s = 10.0;
  config.imu_rate_hz = 1000.0;
  config.noise_free = true;
  config.static_start_s = 0.5;
  config.S_g << 1.01, 0.0, 0.0, 0.002, 0.99, 0.0, -0.003, 0.001, 1.02;
  config.T_g << 1e-3, -2e-4, 5e-4, 3e-4, -1e-3, 2e-4, -5e-4, 1e-4, 8e-4;
  config.S_a << 0.98, 0.004, -0.002, 0.001, 1.03, 0.003, -0.005, 0.002, 1.01;
  const SimOutput out = simulate(config);
  const std::vector<ImuSample>& imu = out.dataset.imu;
  const std::vector<GroundTruthState>& truth = out.ground_truth;
  ASSERT_EQ(imu.size(), 10001u);
  ASSERT_EQ(truth.size(), imu.size());

  const Eigen::Matrix3d S_g_inv = out.truth.imu.S_g.inverse(), S_a_inv = out.truth.imu.S_a.inverse();
  const Eigen::Vector3d g_W(0.0, 0.0, -config.gravity);
  std::vector<Eigen::Vector3d> w_B(imu.size()), a_B(imu.size());
  for (size_t k = 0; k < imu.size(); ++k) {
    // The IMU model (conventions) inverted: a_B = S_a^-1 (a~ - b_a), w_B = S_g^-1 (w~ - T_g a_B - b_g).
    a_B[k] = S_a_inv * (imu[k].accel - truth[k].b_a);
    w_B[k] = S_g_inv * (imu[k].gyro - out.truth.imu.T_g * a_B[k] - truth[k].b_g);
  }

  NavState x{Eigen::Vector4d(truth[0].q_W_B.w(), truth[0].q_W_B.x(), truth[0].q_W_B.y(), truth[0].q_W_B.z()),
             truth[0].p_W_B, truth[0].v_W_B};
  double max_rotation_error = 0.0, max_position_error = 0.0, max_velocity_error = 0.0;
  for (size_t k = 0; k + 2 < imu.size(); k += 2) {
    const double h = static_cast<double>(imu[k + 2].t_ns - imu[k].t_ns) / 1e9;
    const NavDerivative k1 = derivative(x, w_B[k], a_B[k], g_W);
    const NavDerivative k2 = derivative(add(x, k1, h / 2), w_B[k + 1], a_B[k + 1], g_W);
    const NavDerivative k3 = derivative(add(x, k2, h / 2), w_B[k + 1], a_B[k + 1], g_W);
    const NavDerivative k4 = derivative(add(x, k3, h), w_B[k + 2], a_B[k + 2], g_W);
    x.q += h / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
    x.q.normalize();
    x.p += h / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
    x.v += h / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);

    const GroundTruthState& t = truth[k + 2];
    const Eigen::AngleAxisd error(t.q_W_B.toRotationMatrix().transpose() * rotation(x.q));
    max_rotation_error = std::max(max_rotation_error, std::abs(error.angle()));
    max_position_error = std::max(max_position_error, (x.p - t.p_W_B).norm());
    max_velocity_error = std::max(max_velocity_error, (x.v - t.v_W_B).norm());
  }
  EXPECT_LE(max_rotation_error, 1e-6);
  EXPECT_LE(max_position_error, 1e-5);
  EXPECT_LE(max_velocity_error, 1e-5);
  std::printf("[ figures  ] 10 s at 1000 Hz: max rotation error %.3g rad, position %.3g m, velocity %.3g m/s\n",
              max_rotation_error, max_position_error, max_velocity_error);

  // The trajectory is not trivial: the comparison covered real motion.
  double max_rate = 0.0, path = 0.0;
  for (size_t k = 1; k < truth.size(); ++k) {
    max_rate = std::max(max_rate, w_B[k].norm());
    path += (truth[k].p_W_B - truth[k - 1].p_W_B).norm();
  }
  EXPECT_GT(max_rate, 1.0);
  EXPECT_GT(path, 2.0);
}

}  // namespace
}  // namespace vic
