// Kalibr's per-sample IMU error lines of results-imucam.txt (io/kalibr_out kalibr_imu_sample_errors)
// on a small simulated dataset fitted by batch-ml, against an independent computation of the same
// definition (the MAP estimate of every IMU sample's white noise given the fit's interval
// residuals): the library chains the integration steps' transition matrices analytically, the test
// perturbs a bias over one step at a time and integrates the interval again (central differences),
// solves for the most probable noise densely and assigns the steps to samples by brute force. The
// text's six IMU figures are recomputed from the test's per-sample errors; the MAP noise's energy is
// checked against the fit's own inertial cost.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "estimate/calibrate.hpp"
#include "estimate/imu_integration.hpp"
#include "io/kalibr_out.hpp"
#include "math/so3.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix96 = Eigen::Matrix<double, 9, 6>;

// EuRoC-like: 200 Hz IMU with the noise of EuRoC's imu.yaml, 20 Hz camera, a 3 ms shift, 5 s.
SimConfig small_config() {
  SimConfig c;
  c.seed = 71;
  c.duration_s = 5.0;
  c.imu_rate_hz = 200.0;
  c.camera_rate_hz = 20.0;
  c.timeshift_cam_imu = 0.003;
  c.imu_noise.gyroscope_noise_density = 1.6968e-4;
  c.imu_noise.gyroscope_random_walk = 1.9393e-5;
  c.imu_noise.accelerometer_noise_density = 2.0e-3;
  c.imu_noise.accelerometer_random_walk = 3.0e-3;
  c.imu_noise.update_rate = 200.0;
  return c;
}

NavState state_in_target(const FrameStateEstimate& f, const Eigen::Matrix3d& R_T_W) {
  NavState x;
  x.R_T_B = R_T_W * f.R_W_B;
  x.p_T_B = R_T_W * f.p_W_B;
  x.v_T_B = R_T_W * f.v_W_B;
  x.b_g = f.b_g;
  x.b_a = f.b_a;
  return x;
}

// The interval residual of Nikolic 2016 eq. 21 (attitude, position, velocity), written out here.
Eigen::Matrix<double, 9, 1> nav_residual(const NavState& cur, const NavState& pred) {
  Eigen::Matrix<double, 9, 1> e;
  e << Log(cur.R_T_B * pred.R_T_B.transpose()), cur.p_T_B - pred.p_T_B, cur.v_T_B - pred.v_T_B;
  return e;
}

// The samples' MAP noise (rad/s, m/s^2) given the residuals of every interval of `r`, by brute
// force: the interval integrated step by step (the integrator's nodes: t_a, the refined samples
// inside, t_b), G_j = d e / d n_j by central differences of a bias held over step j alone (the noise
// of a step enters where the bias does: w~ = S_g w_B + T_g a_B + b_g + n_g, a~ = S_a a_B + b_a + n_a),
// e = G n solved for its most probable n with n_j ~ N(0, sigma^2 / h_j), and each step's estimate
// given to the measured sample nearest to the step's middle, weighted by its length.
struct IndependentMap {
  std::vector<int64_t> t_ns;
  std::vector<Vector6d> noise;
};

IndependentMap independent_map(const CalibrationResult& r, const Dataset& d) {
  const ResidualDetails& det = *r.details;
  const Eigen::Matrix3d R_T_W = det.R_W_T.transpose();
  const int64_t t0_ns = d.imu.front().t_ns;
  const double shift = r.cameras[0].timeshift_cam_imu;
  auto imu_time = [&](int64_t t_ns) { return 1e-9 * static_cast<double>(t_ns - t0_ns) + shift; };
  auto sample_time = [&](int l) { return 1e-9 * static_cast<double>(d.imu[l].t_ns - t0_ns); };
  const ImuIntegrator integrator(d.imu, t0_ns, d.imu_noise);
  const int n = static_cast<int>(d.imu.size());
  Vector6d density2;
  density2 << Eigen::Vector3d::Constant(std::pow(d.imu_noise.gyroscope_noise_density, 2)),
      Eigen::Vector3d::Constant(std::pow(d.imu_noise.accelerometer_noise_density, 2));
  std::vector<Vector6d> weighted_sum(n, Vector6d::Zero());
  std::vector<double> length(n, 0.0);
  for (size_t k = 0; k + 1 < det.frames.size(); ++k) {
    const NavState prev = state_in_target(det.frames[k], R_T_W);
    const NavState cur = state_in_target(det.frames[k + 1], R_T_W);
    const double t_a = imu_time(det.frames[k].t_ns), t_b = imu_time(det.frames[k + 1].t_ns);
    std::vector<double> nodes{t_a};
    for (int i = 0; i < integrator.num_samples(); ++i) {
      if (integrator.time(i) > t_a && integrator.time(i) < t_b) nodes.push_back(integrator.time(i));
    }
    nodes.push_back(t_b);
    const int steps = static_cast<int>(nodes.size()) - 1;
    // The residual with a bias change `delta` of component c (gyro 0-2, accel 3-5) over step j.
    auto residual = [&](int j, int c, double delta) {
      NavState x = prev;
      for (int s = 0; s < steps; ++s) {
        NavState x_step = x;
        if (s == j) (c < 3 ? x_step.b_g(c) : x_step.b_a(c - 3)) += delta;
        ImuPrediction p;
        EXPECT_TRUE(integrator.integrate(nodes[s], nodes[s + 1], x_step, r.imu, r.gravity_target,
                                         ImuIntegrator::Jacobians::kNone, &p));
        p.end.b_g = x.b_g;
        p.end.b_a = x.b_a;
        x = p.end;
      }
      return nav_residual(cur, x);
    };
    const Eigen::Matrix<double, 9, 1> e = residual(-1, 0, 0.0);
    std::vector<Matrix96> G(steps);
    Eigen::Matrix<double, 9, 9> C = Eigen::Matrix<double, 9, 9>::Zero();
    const double delta = 1e-4;
    for (int j = 0; j < steps; ++j) {
      // The true rate is the one integrated with the bias plus the noise: 0 = e(b + n) ~ e - G n.
      for (int c = 0; c < 6; ++c) G[j].col(c) = (residual(j, c, -delta) - residual(j, c, delta)) / (2.0 * delta);
      C += G[j] * (density2 / (nodes[j + 1] - nodes[j])).asDiagonal() * G[j].transpose();
    }
    const Eigen::Matrix<double, 9, 1> y = C.llt().solve(e);
    for (int j = 0; j < steps; ++j) {
      const double middle = 0.5 * (nodes[j] + nodes[j + 1]);
      int nearest = 0;
      for (int l = 1; l < n; ++l) {
        if (std::abs(sample_time(l) - middle) < std::abs(sample_time(nearest) - middle)) nearest = l;
      }
      const double h = nodes[j + 1] - nodes[j];
      weighted_sum[nearest] += h * (density2 / h).cwiseProduct(G[j].transpose() * y);  // h x E[n_j | e]
      length[nearest] += h;
    }
  }
  IndependentMap out;
  const double t_first = imu_time(det.frames.front().t_ns), t_last = imu_time(det.frames.back().t_ns);
  for (int l = 0; l < n; ++l) {
    if (sample_time(l) < t_first || sample_time(l) > t_last) continue;
    out.t_ns.push_back(d.imu[l].t_ns);
    out.noise.push_back(weighted_sum[l] / length[l]);
  }
  return out;
}

// numpy's mean, median and (population) std, computed here.
struct Stats {
  double mean = 0.0, median = 0.0, std = 0.0;
};
Stats stats_of(std::vector<double> x) {
  Stats s;
  for (double v : x) s.mean += v / static_cast<double>(x.size());
  for (double v : x) s.std += (v - s.mean) * (v - s.mean) / static_cast<double>(x.size());
  s.std = std::sqrt(s.std);
  std::sort(x.begin(), x.end());
  const size_t m = x.size() / 2;
  s.median = x.size() % 2 ? x[m] : 0.5 * (x[m - 1] + x[m]);
  return s;
}

// The three numbers of a Kalibr line "LABEL mean M, median D, std: S" of the text.
Stats parse_line(const std::string& text, const std::string& label) {
  const size_t at = text.find(label);
  EXPECT_NE(at, std::string::npos) << label;
  Stats s;
  if (at == std::string::npos) return s;
  const std::string line = text.substr(at + label.size(), text.find('\n', at) - at - label.size());
  EXPECT_EQ(std::sscanf(line.c_str(), " mean %lf, median %lf, std: %lf", &s.mean, &s.median, &s.std), 3) << line;
  return s;
}

class KalibrImuErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new SimOutput(simulate(small_config()));
    CalibrationOptions o;
    o.keep_residual_details = true;
    result_ = new CalibrationResult(calibrate(sim_->dataset, VIC_BACKEND_BATCH_ML, o));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete sim_;
  }
  static SimOutput* sim_;
  static CalibrationResult* result_;
};
SimOutput* KalibrImuErrors::sim_ = nullptr;
CalibrationResult* KalibrImuErrors::result_ = nullptr;

// The relative RMS difference of the per-sample errors of the library and of the independent
// computation (both must list the same samples).
double relative_rms_difference(const KalibrImuSampleErrors& lib, const IndependentMap& ref, bool gyro) {
  EXPECT_EQ(lib.t_ns, ref.t_ns);
  double diff = 0.0, norm = 0.0;
  for (size_t l = 0; l < std::min(lib.t_ns.size(), ref.t_ns.size()); ++l) {
    const Eigen::Vector3d a = gyro ? lib.gyro[l] : lib.accel[l];
    const Eigen::Vector3d b = gyro ? ref.noise[l].head<3>() : ref.noise[l].tail<3>();
    diff += (a - b).squaredNorm();
    norm += b.squaredNorm();
  }
  return std::sqrt(diff / norm);
}

TEST_F(KalibrImuErrors, TheTestsResidualsAreTheFitsOwn) {
  // Whitened by the fit's Q (the dataset's noise, scale 1), the residuals the independent
  // computation starts from are the ones the fit kept.
  const ResidualDetails& det = *result_->details;
  const Dataset& d = sim_->dataset;
  const int64_t t0_ns = d.imu.front().t_ns;
  const ImuIntegrator integrator(d.imu, t0_ns, d.imu_noise);
  const Eigen::Matrix3d R_T_W = det.R_W_T.transpose();
  const double shift = result_->cameras[0].timeshift_cam_imu;
  ASSERT_EQ(det.imu_intervals.size() + 1, det.frames.size());
  for (size_t k = 0; k + 1 < det.frames.size(); ++k) {
    ImuPrediction p;
    ASSERT_TRUE(integrator.integrate(1e-9 * static_cast<double>(det.frames[k].t_ns - t0_ns) + shift,
                                     1e-9 * static_cast<double>(det.frames[k + 1].t_ns - t0_ns) + shift,
                                     state_in_target(det.frames[k], R_T_W), result_->imu, result_->gravity_target,
                                     ImuIntegrator::Jacobians::kState, &p));
    const Eigen::Matrix<double, 9, 1> white =
        p.Q_nav.llt().matrixL().solve(nav_residual(state_in_target(det.frames[k + 1], R_T_W), p.end));
    Eigen::Matrix<double, 9, 1> kept;
    kept << det.imu_intervals[k].gyro_white, det.imu_intervals[k].accel_white;
    EXPECT_LT((white - kept).norm(), 1e-6 * (1.0 + kept.norm())) << "interval " << k;
  }
}

TEST_F(KalibrImuErrors, PerSampleErrorsMatchAnIndependentMapEstimate) {
  const KalibrImuSampleErrors lib = kalibr_imu_sample_errors(*result_, sim_->dataset);
  const IndependentMap ref = independent_map(*result_, sim_->dataset);
  ASSERT_GT(lib.t_ns.size(), 700u);  // ~ 4.8 s of 200 Hz samples between the first and last frame
  // The same definition by analytic chaining and by central differences (O(delta^2) ~ 1e-8
  // relative; nonlinearity of the noise's effect, ~ delta / |rate|, below 1e-5).
  const double tol = 1e-4;
  EXPECT_LT(relative_rms_difference(lib, ref, true), tol);
  EXPECT_LT(relative_rms_difference(lib, ref, false), tol);

  // The text: Kalibr's six IMU figures from the independent per-sample errors.
  const std::string text = kalibr_results_text(*result_, sim_->dataset);
  const double sqrt_rate = std::sqrt(sim_->dataset.imu_noise.update_rate);
  std::vector<double> g, a, g_normalized, a_normalized;
  for (const Vector6d& n : ref.noise) {
    g.push_back(n.head<3>().norm());
    a.push_back(n.tail<3>().norm());
    g_normalized.push_back(g.back() / (sim_->dataset.imu_noise.gyroscope_noise_density * sqrt_rate));
    a_normalized.push_back(a.back() / (sim_->dataset.imu_noise.accelerometer_noise_density * sqrt_rate));
  }
  const std::pair<const char*, std::vector<double>*> lines[] = {
      {"Gyroscope error (imu0):        ", &g_normalized},
      {"Accelerometer error (imu0):    ", &a_normalized},
      {"Gyroscope error (imu0) [rad/s]:     ", &g},
      {"Accelerometer error (imu0) [m/s^2]: ", &a}};
  for (const auto& [label, values] : lines) {
    const Stats want = stats_of(*values);
    const Stats got = parse_line(text, label);
    EXPECT_NEAR(got.mean / want.mean, 1.0, tol) << label;
    EXPECT_NEAR(got.median / want.median, 1.0, tol) << label;
    EXPECT_NEAR(got.std / want.std, 1.0, tol) << label;
  }
}

TEST_F(KalibrImuErrors, AnyModelNotOnlyTheFittedOne) {
  // The definition holds for any intrinsics and shift (larger residuals, the Log's Jacobian and the
  // g-sensitivity's coupling of the accelerometer noise into the attitude at work).
  CalibrationResult r = *result_;
  r.imu.S_g << 1.01, 0.0, 0.0, 0.004, 0.99, 0.0, -0.003, 0.002, 1.005;
  r.imu.T_g << 2e-3, -1e-3, 5e-4, 4e-4, 1.5e-3, -6e-4, 7e-4, 8e-4, -2e-3;
  r.imu.S_a << 1.008, 0.003, -0.002, 0.001, 0.994, 0.004, -0.003, 0.002, 1.003;
  r.cameras[0].timeshift_cam_imu += 0.002;
  const KalibrImuSampleErrors lib = kalibr_imu_sample_errors(r, sim_->dataset);
  const IndependentMap ref = independent_map(r, sim_->dataset);
  EXPECT_LT(relative_rms_difference(lib, ref, true), 1e-4);
  EXPECT_LT(relative_rms_difference(lib, ref, false), 1e-4);
}

TEST_F(KalibrImuErrors, MapEnergyIsTheFitsInertialWhiteCost) {
  // The MAP noise of an interval has the whitened energy e^T C^-1 e (the minimum-energy noise that
  // explains e), C ~ the fit's Q: over the samples, sum |n|^2 / sigma_d^2 is the fit's white
  // inertial cost, less what averaging over each sample's window (two steps) removes (Jensen).
  const KalibrImuSampleErrors lib = kalibr_imu_sample_errors(*result_, sim_->dataset);
  const ImuNoise& noise = sim_->dataset.imu_noise;
  const double rate = noise.update_rate;
  double energy = 0.0;
  for (size_t l = 0; l < lib.t_ns.size(); ++l) {
    energy += lib.gyro[l].squaredNorm() / (std::pow(noise.gyroscope_noise_density, 2) * rate) +
              lib.accel[l].squaredNorm() / (std::pow(noise.accelerometer_noise_density, 2) * rate);
  }
  const double white_cost = result_->cost_parts.gyro_white + result_->cost_parts.accel_white;
  EXPECT_LT(energy, white_cost * 1.01);
  EXPECT_GT(energy, white_cost * 0.9);
}

TEST_F(KalibrImuErrors, WithoutDetailsTheLinesSaySo) {
  CalibrationResult r = *result_;
  r.details.reset();
  const std::string text = kalibr_results_text(r, sim_->dataset);
  EXPECT_NE(text.find("Gyroscope error (imu0) [rad/s]:     n/a"), std::string::npos) << text;
  EXPECT_THROW(kalibr_imu_sample_errors(r, sim_->dataset), Error);
  // A dataset whose IMU does not span the frames is refused, not integrated from the clamp.
  Dataset short_imu = sim_->dataset;
  short_imu.imu.resize(short_imu.imu.size() / 2);
  EXPECT_THROW(kalibr_imu_sample_errors(*result_, short_imu), Error);
}

}  // namespace
}  // namespace vic
