// The sensitivity-propagation Jacobian of the ekf-pem criterion (lib/estimate/ekf_sensitivity)
// against central finite differences of the filter itself (tests/unit/jacobian_check.hpp), on a
// short simulated sequence, for every parameter group of the full IMU model, the time shift
// included, at a theta away from the truth.
#include <gtest/gtest.h>

#include <vector>

#include "estimate/ekf_filter.hpp"
#include "jacobian_check.hpp"
#include "math/so3.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

struct SimulatedSequence {
  SimOutput sim;
  std::vector<EkfFrame> frames;
};

SimulatedSequence simulated_sequence() {
  SimulatedSequence s;
  SimConfig c;
  c.seed = 4;
  c.duration_s = 2.0;
  c.timeshift_cam_imu = 0.0013;  // frame instants off the IMU nodes (the input is piecewise linear)
  s.sim = simulate(c);
  const Eigen::Matrix4d T_T_W = s.sim.T_W_T.inverse();
  const int64_t t0 = s.sim.dataset.imu.front().t_ns;
  const std::vector<Frame>& frames = s.sim.dataset.cameras[0].frames;
  for (size_t k = 2; k < 14 && k < frames.size(); ++k) {
    const Frame& fr = frames[k];
    EkfFrame f;
    f.t_cam = 1e-9 * static_cast<double>(fr.t_ns - t0);
    f.observations = fr.observations;
    const Eigen::Matrix4d T_T_C = T_T_W * sim_trajectory(c).T_W_C(sim_time_s(fr.t_ns));
    f.R_T_C = T_T_C.topLeftCorner<3, 3>() * Exp(Eigen::Vector3d(1e-3, -2e-3, 5e-4));
    f.p_T_C = T_T_C.topRightCorner<3, 1>() + Eigen::Vector3d(2e-3, -1e-3, 3e-3);
    s.frames.push_back(f);
  }
  return s;
}

TEST(EkfSensitivity, JacobianMatchesFiniteDifferences) {
  const SimulatedSequence s = simulated_sequence();
  const CameraModel& camera = *s.sim.dataset.cameras[0].model;
  const EkfPredictor ekf(camera, s.sim.dataset.imu, s.sim.dataset.imu.front().t_ns, s.sim.dataset.imu_noise,
                         s.frames, 0.4);
  // theta off the truth in every group, so that no derivative vanishes by symmetry.
  const Eigen::Matrix4d T_cam_imu = s.sim.truth.cameras[0].T_cam_imu;
  EkfTheta theta;
  theta.R_C_B = T_cam_imu.topLeftCorner<3, 3>() * Exp(Eigen::Vector3d(2e-3, -1e-3, 3e-3));
  theta.p_B_C = -theta.R_C_B.transpose() * T_cam_imu.topRightCorner<3, 1>() + Eigen::Vector3d(3e-3, -2e-3, 1e-3);
  theta.b_g = s.sim.truth.gyro_bias + Eigen::Vector3d(1e-3, -2e-3, 1.5e-3);
  theta.b_a = s.sim.truth.accel_bias + Eigen::Vector3d(0.02, -0.01, 0.03);
  theta.g_T = s.sim.truth.gravity_target + Eigen::Vector3d(0.02, -0.03, 0.01);
  theta.timeshift = 0.0013 + 4e-4;
  theta.imu.S_g << 1.01, 0.0, 0.0, 0.002, 0.99, 0.0, -0.001, 0.003, 1.005;
  theta.imu.S_a << 0.99, 0.002, -0.001, 0.001, 1.01, 0.002, -0.002, 0.001, 1.003;
  theta.imu.T_g << 1e-4, -2e-4, 3e-4, 2e-4, 1e-4, -1e-4, -3e-4, 2e-4, 1e-4;
  EkfLayout L;
  L.rotation = L.add(3);
  L.translation = L.add(3);
  L.gyro_bias = L.add(3);
  L.accel_bias = L.add(3);
  L.gravity = L.add(3);
  L.timeshift = L.add(1);
  L.S_g = L.add(6);
  L.T_g = L.add(9);
  L.S_a = L.add(9);

  const int rows = ekf.row_offset(ekf.num_frames());
  std::vector<double> eps_run(rows), eps_sens(rows);
  ASSERT_TRUE(ekf.run(theta, ekf.num_frames(), eps_run.data()));
  Eigen::MatrixXd J;
  ASSERT_TRUE(ekf.run_sensitivity(theta, L, ekf.num_frames(), eps_sens.data(), &J));
  EXPECT_EQ(eps_sens, eps_run);  // the same filter, bit for bit
  ASSERT_EQ(J.rows(), rows);
  ASSERT_EQ(J.cols(), L.dim);

  const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
    Eigen::VectorXd e(rows);
    EXPECT_TRUE(ekf.run(ekf_apply_step(theta, L, d), ekf.num_frames(), e.data()));
    return e;
  };
  test::JacobianCheckOptions options;
  options.relative_step = 1e-6;
  options.abs_floor = 1.0;  // entries reach ~1e3 per unit of theta; below 1 compared absolutely
  test::expect_jacobian_near(f, Eigen::VectorXd::Zero(L.dim), J, 1e-5, options);  // measured worst 1e-6 (S_a)
}

}  // namespace
}  // namespace vic
