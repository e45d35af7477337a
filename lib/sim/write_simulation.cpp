// write_simulation (sim/simulator.hpp): the dataset folder, truth.yaml and the ground-truth CSV.
#include <string>

#include "io/atomic_file.hpp"
#include "io/euroc.hpp"
#include "io/number_format.hpp"
#include "models/imu_model.hpp"
#include "sim/render_frames.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

void append_numbers(std::string& out, const double* values, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += ", ";
    out += format_yaml_double(values[i]);
  }
  out += ']';
}

void append_vector(std::string& out, const char* key, const Eigen::Vector3d& v) {
  out += key;
  out += ": ";
  append_numbers(out, v.data(), 3);
  out += '\n';
}

template <int N>
void append_matrix(std::string& out, const char* key, const Eigen::Matrix<double, N, N>& M) {
  out += key;
  out += ":\n";
  for (int r = 0; r < N; ++r) {
    const Eigen::Matrix<double, 1, N> row = M.row(r);
    out += "  - ";
    append_numbers(out, row.data(), N);
    out += '\n';
  }
}

void append_scalar(std::string& out, const char* key, double value, const char* indent = "") {
  out += indent;
  out += key;
  out += ": ";
  out += format_yaml_double(value);
  out += '\n';
}

std::string truth_yaml(const SimOutput& out) {
  const SimConfig& c = out.config;
  const CalibrationResult& truth = out.truth;
  const CameraCalibration& cam = truth.cameras.at(0);
  std::string y = "# vic simulate: the truth of this dataset (frames and signs as in vic's conventions)\n";
  y += "seed: " + std::to_string(c.seed) + "\n";
  append_matrix<4>(y, "T_cam_imu", cam.T_cam_imu);
  append_scalar(y, "timeshift_cam_imu", cam.timeshift_cam_imu);
  append_scalar(y, "line_delay", cam.line_delay.value_or(0.0));
  append_matrix<3>(y, "S_g", truth.imu.S_g);
  append_matrix<3>(y, "T_g", truth.imu.T_g);
  append_matrix<3>(y, "S_a", truth.imu.S_a);
  append_vector(y, "gyro_bias", truth.gyro_bias);
  append_vector(y, "accel_bias", truth.accel_bias);
  append_vector(y, "gravity_target", truth.gravity_target);
  append_scalar(y, "gravity", c.gravity);
  append_matrix<4>(y, "T_world_target", out.T_W_T);
  y += "imu_model: ";
  y += imu_model_name(truth.imu_model);
  y += '\n';

  const CameraModel& camera = *cam.camera;
  y += "camera:\n  camera_model: ";
  y += camera.camera_model_name();
  y += "\n  distortion_model: ";
  y += camera.distortion_model_name();
  y += "\n  intrinsics: ";
  append_numbers(y, camera.params().data(), camera.num_intrinsics());
  y += "\n  distortion_coeffs: ";
  append_numbers(y, camera.params().data() + camera.num_intrinsics(), camera.num_params() - camera.num_intrinsics());
  y += "\n  resolution: [" + std::to_string(camera.width()) + ", " + std::to_string(camera.height()) + "]\n";

  // The noise actually applied (the written imu.yaml states c.imu_noise).
  const double scale = c.noise_free ? 0.0 : c.imu_noise_scale;
  y += "imu_noise:\n";
  append_scalar(y, "gyroscope_noise_density", c.imu_noise.gyroscope_noise_density * scale, "  ");
  append_scalar(y, "gyroscope_random_walk", c.imu_noise.gyroscope_random_walk * scale, "  ");
  append_scalar(y, "accelerometer_noise_density", c.imu_noise.accelerometer_noise_density * scale, "  ");
  append_scalar(y, "accelerometer_random_walk", c.imu_noise.accelerometer_random_walk * scale, "  ");
  append_scalar(y, "update_rate", c.imu_rate_hz, "  ");
  append_scalar(y, "imu_noise_scale", c.noise_free ? 0.0 : c.imu_noise_scale);
  y += "bias_instability:\n";
  append_scalar(y, "gyro_sigma", c.noise_free ? 0.0 : c.bias_instability.gyro_sigma, "  ");
  append_scalar(y, "gyro_correlation_time_s", c.bias_instability.gyro_correlation_time_s, "  ");
  append_scalar(y, "accel_sigma", c.noise_free ? 0.0 : c.bias_instability.accel_sigma, "  ");
  append_scalar(y, "accel_correlation_time_s", c.bias_instability.accel_correlation_time_s, "  ");
  append_scalar(y, "pixel_noise_px", c.noise_free ? 0.0 : c.pixel_noise_px);
  append_scalar(y, "outlier_fraction", c.noise_free ? 0.0 : c.outlier_fraction);
  append_scalar(y, "outlier_magnitude_px", c.outlier_magnitude_px);
  append_scalar(y, "reprojection_rms_px", truth.reprojection_rms_px);
  return y;
}

// EuRoC's mav0/state_groundtruth_estimate0/data.csv, R = W and S = B.
std::string groundtruth_csv(const std::vector<GroundTruthState>& states) {
  std::string csv =
      "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
      "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],"
      "b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]\n";
  csv.reserve(csv.size() + states.size() * 360);
  for (const GroundTruthState& s : states) {
    append_int(csv, s.t_ns);
    const double values[16] = {s.p_W_B.x(), s.p_W_B.y(), s.p_W_B.z(), s.q_W_B.w(), s.q_W_B.x(), s.q_W_B.y(),
                               s.q_W_B.z(), s.v_W_B.x(), s.v_W_B.y(), s.v_W_B.z(), s.b_g.x(),   s.b_g.y(),
                               s.b_g.z(),   s.b_a.x(),   s.b_a.y(),   s.b_a.z()};
    for (double v : values) {
      csv += ',';
      append_double(csv, v);
    }
    csv += '\n';
  }
  return csv;
}

}  // namespace

void write_simulation(const SimOutput& out, const std::string& out_dir) {
  if (out.config.images) write_sim_images(out, out_dir);  // before data.csv names them
  write_dataset(out.dataset, out_dir);
  write_file_atomic(out_dir + "/mav0/state_groundtruth_estimate0/data.csv", groundtruth_csv(out.ground_truth));
  write_file_atomic(out_dir + "/truth.yaml", truth_yaml(out));
}

}  // namespace vic
