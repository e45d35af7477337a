// write_simulation: the dataset folder loads back to the simulated dataset exactly, truth.yaml holds
// the truth under the names the independent checks read, and the ground-truth CSV is EuRoC's format
// at full precision.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <fstream>
#include <sstream>

#include "io/euroc.hpp"
#include "sim/simulator.hpp"
#include "test_io_util.hpp"

namespace vic {
namespace {

class SimWrite : public test::IoTest {};

template <int R, int C>
Eigen::Matrix<double, R, C> yaml_matrix(const YAML::Node& node) {
  Eigen::Matrix<double, R, C> M;
  EXPECT_EQ(node.size(), static_cast<size_t>(R));
  for (int r = 0; r < R; ++r) {
    EXPECT_EQ(node[r].size(), static_cast<size_t>(C));
    for (int c = 0; c < C; ++c) M(r, c) = node[r][c].as<double>();
  }
  return M;
}

Eigen::Vector3d yaml_vector(const YAML::Node& node) {
  EXPECT_EQ(node.size(), 3u);
  return Eigen::Vector3d(node[0].as<double>(), node[1].as<double>(), node[2].as<double>());
}

TEST_F(SimWrite, DatasetTruthAndGroundTruthRoundTrip) {
  SimConfig config;
  config.seed = 7;
  config.duration_s = 3.0;
  config.timeshift_cam_imu = 0.0031;
  config.line_delay = 1.5e-5;
  config.S_g << 1.01, 0.0, 0.0, 0.002, 0.99, 0.0, -0.001, 0.003, 1.005;
  config.T_g(0, 2) = 1e-3;
  config.S_a(1, 0) = 0.004;
  config.camchain_error.focal_scale = 1.01;
  const SimOutput out = simulate(config);
  write_simulation(out, dir_.string());

  const Dataset loaded = load_dataset(dir_.string());
  ASSERT_EQ(loaded.imu.size(), out.dataset.imu.size());
  for (size_t k = 0; k < loaded.imu.size(); ++k) {
    ASSERT_EQ(loaded.imu[k].t_ns, out.dataset.imu[k].t_ns);
    ASSERT_EQ(loaded.imu[k].gyro, out.dataset.imu[k].gyro);
    ASSERT_EQ(loaded.imu[k].accel, out.dataset.imu[k].accel);
  }
  ASSERT_EQ(loaded.cameras.size(), 1u);
  const std::vector<Frame>& frames = loaded.cameras[0].frames;
  ASSERT_EQ(frames.size(), out.dataset.cameras[0].frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    const Frame& a = frames[f];
    const Frame& b = out.dataset.cameras[0].frames[f];
    ASSERT_EQ(a.t_ns, b.t_ns);
    ASSERT_EQ(a.observations.size(), b.observations.size());
    for (size_t i = 0; i < a.observations.size(); ++i) {
      ASSERT_EQ(a.observations[i].point_id, b.observations[i].point_id);
      ASSERT_EQ(a.observations[i].uv, b.observations[i].uv);
    }
  }
  EXPECT_EQ(loaded.cameras[0].model->params(), out.dataset.cameras[0].model->params());  // the written camera
  EXPECT_NE(loaded.cameras[0].model->params(), out.truth.cameras[0].camera->params());
  ASSERT_TRUE(loaded.has_imu_noise);
  EXPECT_EQ(loaded.imu_noise.gyroscope_noise_density, config.imu_noise.gyroscope_noise_density);
  EXPECT_EQ(loaded.imu_noise.update_rate, config.imu_rate_hz);
  ASSERT_TRUE(loaded.has_target);
  EXPECT_EQ(loaded.target.num_points(), 144);

  const YAML::Node truth = YAML::LoadFile(path("truth.yaml"));
  EXPECT_EQ(truth["seed"].as<uint64_t>(), 7u);
  EXPECT_EQ((yaml_matrix<4, 4>(truth["T_cam_imu"])), config.T_cam_imu);
  EXPECT_EQ(truth["timeshift_cam_imu"].as<double>(), 0.0031);
  EXPECT_EQ(truth["line_delay"].as<double>(), 1.5e-5);
  EXPECT_EQ((yaml_matrix<3, 3>(truth["S_g"])), config.S_g);
  EXPECT_EQ((yaml_matrix<3, 3>(truth["T_g"])), config.T_g);
  EXPECT_EQ((yaml_matrix<3, 3>(truth["S_a"])), config.S_a);
  EXPECT_EQ(yaml_vector(truth["gyro_bias"]), out.truth.gyro_bias);
  EXPECT_EQ(yaml_vector(truth["accel_bias"]), out.truth.accel_bias);
  EXPECT_EQ(yaml_vector(truth["gravity_target"]), out.truth.gravity_target);
  EXPECT_EQ(truth["gravity"].as<double>(), 9.81);
  EXPECT_EQ((yaml_matrix<4, 4>(truth["T_world_target"])), out.T_W_T);
  EXPECT_EQ(truth["imu_model"].as<std::string>(), "scale-misalignment-gsens");
  const YAML::Node camera = truth["camera"];
  EXPECT_EQ(camera["camera_model"].as<std::string>(), "pinhole");
  EXPECT_EQ(camera["distortion_model"].as<std::string>(), "radtan");
  EXPECT_EQ(camera["intrinsics"].as<std::vector<double>>(), config.camera.intrinsics);  // the true camera
  EXPECT_EQ(camera["distortion_coeffs"].as<std::vector<double>>(), config.camera.distortion_coeffs);
  EXPECT_EQ(camera["resolution"].as<std::vector<int>>(), (std::vector<int>{752, 480}));
  EXPECT_EQ(truth["imu_noise"]["gyroscope_noise_density"].as<double>(), config.imu_noise.gyroscope_noise_density);
  EXPECT_EQ(truth["pixel_noise_px"].as<double>(), 0.3);

  std::ifstream csv(path("mav0/state_groundtruth_estimate0/data.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
            "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],"
            "b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]");
  size_t rows = 0;
  while (std::getline(csv, line)) {
    const GroundTruthState& s = out.ground_truth.at(rows++);
    std::vector<double> v;
    std::stringstream fields(line);
    std::string field;
    std::getline(fields, field, ',');
    EXPECT_EQ(std::stoll(field), s.t_ns);
    while (std::getline(fields, field, ',')) {
      double x = 0.0;
      std::from_chars(field.data(), field.data() + field.size(), x);
      v.push_back(x);
    }
    ASSERT_EQ(v.size(), 16u);
    const double expected[16] = {s.p_W_B.x(), s.p_W_B.y(), s.p_W_B.z(), s.q_W_B.w(), s.q_W_B.x(), s.q_W_B.y(),
                                 s.q_W_B.z(), s.v_W_B.x(), s.v_W_B.y(), s.v_W_B.z(), s.b_g.x(),   s.b_g.y(),
                                 s.b_g.z(),   s.b_a.x(),   s.b_a.y(),   s.b_a.z()};
    for (int i = 0; i < 16; ++i) ASSERT_EQ(v[i], expected[i]) << "row " << rows << " column " << i + 1;
  }
  EXPECT_EQ(rows, out.ground_truth.size());
}

}  // namespace
}  // namespace vic
