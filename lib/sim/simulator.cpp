#include "sim/simulator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.hpp"
#include "math/so3.hpp"
#include "sim/camchain_error.hpp"
#include "sim/random_stream.hpp"
#include "sim/render_frames.hpp"

namespace vic {
namespace {

constexpr int kMaxRollingShutterIterations = 50;
constexpr double kRollingShutterToleranceS = 1e-12;

// The target standing upright, facing -y of W: x_T = x_W, y_T = z_W (up), z_T = -y_W.
Eigen::Matrix3d R_W_upright_target() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = Eigen::Vector3d::UnitZ();
  R.col(2) = -Eigen::Vector3d::UnitY();
  return R;
}

// The tilted target before its roll about the normal.
Eigen::Matrix3d R_W_tilted_target(const SimConfig& c) {
  return R_W_upright_target() * Eigen::AngleAxisd(-c.target_tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// The centre of the target points' bounding box, in T.
Eigen::Vector3d target_centre_T(const Target& target) {
  Eigen::Vector3d lo = target.point(0), hi = lo;
  for (int id = 1; id < target.num_points(); ++id) {
    lo = lo.cwiseMin(target.point(id));
    hi = hi.cwiseMax(target.point(id));
  }
  return 0.5 * (lo + hi);
}

Eigen::Vector3d normal3(RandomStream& r) {
  const double x = r.normal(), y = r.normal(), z = r.normal();
  return Eigen::Vector3d(x, y, z);
}

// A target point's observation before noise.
struct Projection {
  Eigen::Vector2d uv;
  bool valid = false;
};

class CornerProjector {
 public:
  CornerProjector(const SimConfig& c, const Trajectory& trajectory, const CameraModel& camera,
                  const Eigen::Matrix4d& T_W_T)
      : trajectory_(trajectory),
        camera_(camera),
        R_T_W_(T_W_T.topLeftCorner<3, 3>().transpose()),
        R_cam_imu_(c.T_cam_imu.topLeftCorner<3, 3>()),
        t_cam_imu_(c.T_cam_imu.topRightCorner<3, 1>()),
        line_delay_(c.line_delay),
        half_height_(0.5 * camera.height()),
        printed_side_z_(c.target.type == VIC_TARGET_CHECKERBOARD ? -1.0 : 1.0) {}

  // p_W at exposure mid-time t_mid (IMU clock): row v is exposed at t_mid + (v - H/2) line_delay.
  Projection project(const Eigen::Vector3d& p_W, double t_mid) const {
    Projection out;
    double t = t_mid;
    for (int iteration = 0; iteration < kMaxRollingShutterIterations; ++iteration) {
      Eigen::Vector2d uv;
      if (!project_at(p_W, t, &uv)) return out;
      const double t_row = t_mid + (uv.y() - half_height_) * line_delay_;
      if (std::abs(t_row - t) <= kRollingShutterToleranceS) {
        out.uv = uv;
        out.valid = camera_.in_image(uv);
        return out;
      }
      t = t_row;
    }
    return out;  // no fixed point: not observed
  }

 private:
  bool project_at(const Eigen::Vector3d& p_W, double t, Eigen::Vector2d* uv) const {
    Eigen::Matrix3d R_W_B;
    Eigen::Vector3d p_W_B;
    trajectory_.pose(t, &R_W_B, &p_W_B);
    // T_W_C = T_W_B T_cam_imu^-1
    const Eigen::Matrix3d R_W_C = R_W_B * R_cam_imu_.transpose();
    const Eigen::Vector3d p_W_C = p_W_B - R_W_C * t_cam_imu_;
    // Behind the printed side (T's origin = W's origin): +z of an AprilGrid, -z of a checkerboard.
    if (printed_side_z_ * (R_T_W_ * p_W_C).z() <= 0.0) return false;
    const Eigen::Vector3d p_C = R_W_C.transpose() * (p_W - p_W_C);
    if (p_C.z() <= 0.0) return false;
    return camera_.project(p_C, uv);
  }

  const Trajectory& trajectory_;
  const CameraModel& camera_;
  Eigen::Matrix3d R_T_W_;
  Eigen::Matrix3d R_cam_imu_;
  Eigen::Vector3d t_cam_imu_;
  double line_delay_;
  double half_height_;
  double printed_side_z_;  // the sign of z_T on the target's printed side
};

vic_imu_model imu_model_of(const SimConfig& c) {
  if (!c.T_g.isZero(0.0)) return VIC_IMU_SCALE_MISALIGNMENT_GSENS;
  if (c.S_g != Eigen::Matrix3d::Identity() || c.S_a != Eigen::Matrix3d::Identity()) {
    return VIC_IMU_SCALE_MISALIGNMENT;
  }
  return VIC_IMU_CALIBRATED;
}

// The IMU samples and ground truth; returns the biases' means.
void simulate_imu(const SimConfig& c, const Trajectory& trajectory, SimOutput* out, Eigen::Vector3d* mean_b_g,
                  Eigen::Vector3d* mean_b_a) {
  const double noise_scale = c.noise_free ? 0.0 : c.imu_noise_scale;
  const ImuNoise& stated = c.imu_noise;
  // Discrete white-noise std = density x sqrt(rate) (conventions "IMU model").
  const double sigma_g = stated.gyroscope_noise_density * noise_scale * std::sqrt(c.imu_rate_hz);
  const double sigma_a = stated.accelerometer_noise_density * noise_scale * std::sqrt(c.imu_rate_hz);
  const double walk_g = stated.gyroscope_random_walk * noise_scale;
  const double walk_a = stated.accelerometer_random_walk * noise_scale;
  const double instability_g = c.noise_free ? 0.0 : c.bias_instability.gyro_sigma;
  const double instability_a = c.noise_free ? 0.0 : c.bias_instability.accel_sigma;

  RandomStream gyro_noise(c.seed, SimStream::kGyroNoise), accel_noise(c.seed, SimStream::kAccelNoise);
  RandomStream gyro_walk(c.seed, SimStream::kGyroBiasWalk), accel_walk(c.seed, SimStream::kAccelBiasWalk);
  RandomStream gyro_instability(c.seed, SimStream::kGyroBiasInstability);
  RandomStream accel_instability(c.seed, SimStream::kAccelBiasInstability);

  const Eigen::Vector3d g_W(0.0, 0.0, -c.gravity);
  Eigen::Vector3d b_g_walk = c.gyro_bias, b_a_walk = c.accel_bias;
  // Gauss-Markov components start from their stationary distribution.
  Eigen::Vector3d beta_g = instability_g > 0.0 ? Eigen::Vector3d(instability_g * normal3(gyro_instability))
                                               : Eigen::Vector3d::Zero();
  Eigen::Vector3d beta_a = instability_a > 0.0 ? Eigen::Vector3d(instability_a * normal3(accel_instability))
                                               : Eigen::Vector3d::Zero();

  const int64_t num_samples = static_cast<int64_t>(std::floor(c.duration_s * c.imu_rate_hz + 1e-9)) + 1;
  out->dataset.imu.reserve(num_samples);
  out->ground_truth.reserve(num_samples);
  mean_b_g->setZero();
  mean_b_a->setZero();
  auto stamp_offset_ns = [&](int64_t k) { return std::llround(static_cast<double>(k) * 1e9 / c.imu_rate_hz); };
  for (int64_t k = 0; k < num_samples; ++k) {
    const int64_t offset_ns = stamp_offset_ns(k);
    const double t = static_cast<double>(offset_ns) / 1e9;
    const KinematicState s = trajectory.state(t);
    const Eigen::Vector3d a_B = s.R_W_B.transpose() * (s.a_W_B - g_W);  // specific force in B
    const Eigen::Vector3d b_g = b_g_walk + beta_g, b_a = b_a_walk + beta_a;

    ImuSample sample;
    sample.t_ns = kSimEpochNs + offset_ns;
    sample.gyro = c.S_g * s.w_B + c.T_g * a_B + b_g;  // Nikolic 2016 eq. 10a
    sample.accel = c.S_a * a_B + b_a;                 // Nikolic 2016 eq. 10b
    if (sigma_g > 0.0) sample.gyro += sigma_g * normal3(gyro_noise);
    if (sigma_a > 0.0) sample.accel += sigma_a * normal3(accel_noise);
    out->dataset.imu.push_back(sample);

    GroundTruthState truth;
    truth.t_ns = sample.t_ns;
    truth.p_W_B = s.p_W_B;
    truth.v_W_B = s.v_W_B;
    const Quaternion q = quat_from_rotation(s.R_W_B);
    truth.q_W_B = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    truth.b_g = b_g;
    truth.b_a = b_a;
    out->ground_truth.push_back(truth);
    *mean_b_g += b_g;
    *mean_b_a += b_a;

    if (k + 1 == num_samples) break;
    const double dt = static_cast<double>(stamp_offset_ns(k + 1) - offset_ns) / 1e9;
    // Random walk (Nikolic 2016 eq. 9, tau = infinity): b_{k+1} = b_k + sigma_b sqrt(dt) n.
    if (walk_g > 0.0) b_g_walk += walk_g * std::sqrt(dt) * normal3(gyro_walk);
    if (walk_a > 0.0) b_a_walk += walk_a * std::sqrt(dt) * normal3(accel_walk);
    // Exact discretisation of d beta = -beta / tau dt + sigma sqrt(2 / tau) dW.
    if (instability_g > 0.0) {
      const double phi = std::exp(-dt / c.bias_instability.gyro_correlation_time_s);
      beta_g = phi * beta_g + instability_g * std::sqrt(1.0 - phi * phi) * normal3(gyro_instability);
    }
    if (instability_a > 0.0) {
      const double phi = std::exp(-dt / c.bias_instability.accel_correlation_time_s);
      beta_a = phi * beta_a + instability_a * std::sqrt(1.0 - phi * phi) * normal3(accel_instability);
    }
  }
  *mean_b_g /= static_cast<double>(num_samples);
  *mean_b_a /= static_cast<double>(num_samples);
}

// The frames of corners; returns the sum of squared pixel errors added and their count.
void simulate_corners(const SimConfig& c, const Trajectory& trajectory, const CameraModel& camera,
                      const Eigen::Matrix4d& T_W_T, CameraStream* stream, double* sum_sq_error,
                      int64_t* num_coordinates) {
  const Target& target = c.target;
  const int num_points = target.num_points();
  const Eigen::Matrix3d R_W_T = T_W_T.topLeftCorner<3, 3>();
  std::vector<Eigen::Vector3d> p_T(num_points), p_W(num_points);
  for (int id = 0; id < num_points; ++id) {
    p_T[id] = target.point(id);
    p_W[id] = R_W_T * p_T[id];  // T's origin = W's origin
  }
  const double sigma_px = c.noise_free ? 0.0 : c.pixel_noise_px;
  const double outlier_fraction = c.noise_free ? 0.0 : c.outlier_fraction;
  RandomStream pixel_noise(c.seed, SimStream::kPixelNoise), outliers(c.seed, SimStream::kOutliers);
  const CornerProjector projector(c, trajectory, camera, T_W_T);
  const double u_max = camera.width() - 0.5, v_max = camera.height() - 0.5;

  std::vector<Projection> projections(num_points);
  std::vector<char> keep(num_points);
  *sum_sq_error = 0.0;
  *num_coordinates = 0;
  for (const int64_t t_ns : sim_camera_stamps_ns(c)) {
    const double t_mid = sim_time_s(t_ns) + c.timeshift_cam_imu;  // the exposure on the IMU clock
    for (int id = 0; id < num_points; ++id) projections[id] = projector.project(p_W[id], t_mid);
    int num_kept = 0;
    if (target.type == VIC_TARGET_APRILGRID) {
      std::fill(keep.begin(), keep.end(), 0);
      for (int tag = 0; tag < target.num_tags(); ++tag) {
        const std::array<int, 4> ids = target.tag_corner_ids(tag);
        const bool seen = std::all_of(ids.begin(), ids.end(), [&](int id) { return projections[id].valid; });
        if (!seen) continue;
        for (int id : ids) keep[id] = 1;
        num_kept += 4;
      }
    } else {
      const bool whole =
          std::all_of(projections.begin(), projections.end(), [](const Projection& p) { return p.valid; });
      std::fill(keep.begin(), keep.end(), whole ? 1 : 0);
      num_kept = whole ? num_points : 0;
    }
    if (num_kept < kSimMinCornersPerFrame) continue;

    Frame frame;
    frame.t_ns = t_ns;
    frame.observations.reserve(num_kept);
    for (int id = 0; id < num_points; ++id) {
      if (!keep[id]) continue;
      // Fixed draws per corner, so the outliers of a smaller fraction are among those of a larger one.
      const double n_u = pixel_noise.normal(), n_v = pixel_noise.normal();
      const double is_outlier = outliers.uniform(), angle = 2.0 * M_PI * outliers.uniform(),
                   length = c.outlier_magnitude_px * (0.5 + 0.5 * outliers.uniform());
      Observation obs;
      obs.point_id = id;
      obs.p_T = p_T[id];
      const Eigen::Vector2d& uv_true = projections[id].uv;
      if (is_outlier < outlier_fraction) {
        obs.uv = uv_true + length * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        obs.uv = Eigen::Vector2d(std::clamp(obs.uv.x(), -0.5, u_max), std::clamp(obs.uv.y(), -0.5, v_max));
      } else {
        obs.uv = uv_true + sigma_px * Eigen::Vector2d(n_u, n_v);
      }
      *sum_sq_error += (obs.uv - uv_true).squaredNorm();
      *num_coordinates += 2;
      frame.observations.push_back(obs);
    }
    stream->frames.push_back(std::move(frame));
  }
}

}  // namespace

Eigen::Matrix4d sim_T_world_target(const SimConfig& c) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() =
      R_W_tilted_target(c) * Eigen::AngleAxisd(c.target_roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (c.target.type == VIC_TARGET_CHECKERBOARD) {
    // A checkerboard's z points into the board, its ids row-major from the top-left corner as the
    // camera sees it (conventions, vic.h "Target detection"): the same board, T turned by pi about x.
    T.topLeftCorner<3, 3>() *= Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  }
  return T;  // T's origin = W's origin (conventions)
}

Trajectory sim_trajectory(const SimConfig& c) {
  const Eigen::Matrix4d T_W_T = sim_T_world_target(c);
  const Eigen::Vector3d p_W_look = T_W_T.topLeftCorner<3, 3>() * target_centre_T(c.target);
  // Rest orientation V: z_V = -z_T (toward the target), x_V = x_T, y_V = -y_T of the unrolled target.
  const Eigen::Matrix3d R_W_V = R_W_tilted_target(c) * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return Trajectory(c.trajectory, c.static_start_s, R_W_V, p_W_look, c.T_cam_imu);
}

std::unique_ptr<CameraModel> sim_true_camera(const SimConfig& c) {
  return make_camera(c.camera.camera_model, c.camera.distortion_model, c.camera.intrinsics,
                     c.camera.distortion_coeffs, c.camera.width, c.camera.height);
}

std::unique_ptr<CameraModel> sim_written_camera(const SimConfig& c) {
  return apply_camchain_error(*sim_true_camera(c), c.camchain_error);
}

std::vector<int64_t> sim_camera_stamps_ns(const SimConfig& c) {
  // The exposure (all rows) stays kSimEdgeMarginS inside the IMU recording.
  const double lead = kSimEdgeMarginS + 0.5 * c.camera.height * std::abs(c.line_delay);
  std::vector<int64_t> stamps;
  for (int64_t j = 0;; ++j) {
    const double t_mid = lead + static_cast<double>(j) / c.camera_rate_hz;  // IMU clock
    if (t_mid > c.duration_s - lead) break;
    stamps.push_back(kSimEpochNs + std::llround((t_mid - c.timeshift_cam_imu) * 1e9));
  }
  return stamps;
}

SimOutput simulate(const SimConfig& config) {
  validate_sim_config(config);
  SimOutput out;
  out.config = config;
  const SimConfig& c = out.config;
  const std::shared_ptr<const CameraModel> true_camera = sim_true_camera(c);
  const std::shared_ptr<const CameraModel> written_camera = sim_written_camera(c);
  out.T_W_T = sim_T_world_target(c);
  const Trajectory trajectory = sim_trajectory(c);

  Eigen::Vector3d mean_b_g, mean_b_a;
  simulate_imu(c, trajectory, &out, &mean_b_g, &mean_b_a);

  CameraStream stream;
  stream.name = "cam0";
  stream.model = written_camera;
  double sum_sq_error = 0.0;
  int64_t num_coordinates = 0;
  simulate_corners(c, trajectory, *true_camera, out.T_W_T, &stream, &sum_sq_error, &num_coordinates);
  if (stream.frames.empty()) {
    throw_bad_input("", 0, "no frame sees the target (at least " + std::to_string(kSimMinCornersPerFrame) +
                               " corners): check camera, target, trajectory.standoff_m");
  }
  if (c.images) stream.images = sim_image_refs(c);  // rendered by write_simulation
  out.dataset.cameras.push_back(std::move(stream));
  out.dataset.target = c.target;
  out.dataset.has_target = true;
  out.dataset.imu_noise = c.imu_noise;
  out.dataset.imu_noise.update_rate = c.imu_rate_hz;
  out.dataset.has_imu_noise = true;

  CalibrationResult& truth = out.truth;
  truth.backend = "truth";
  truth.imu_model = imu_model_of(c);
  truth.converged = true;
  CameraCalibration camera;
  camera.name = "cam0";
  camera.T_cam_imu = c.T_cam_imu;
  camera.timeshift_cam_imu = c.timeshift_cam_imu;
  camera.line_delay = c.line_delay;
  camera.camera = true_camera;
  truth.cameras.push_back(camera);
  truth.imu.S_g = c.S_g;
  truth.imu.T_g = c.T_g;
  truth.imu.S_a = c.S_a;
  truth.gyro_bias = mean_b_g;
  truth.accel_bias = mean_b_a;
  truth.gravity_target = out.T_W_T.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d(0.0, 0.0, -c.gravity);
  truth.reprojection_rms_px =
      num_coordinates > 0 ? std::sqrt(sum_sq_error / static_cast<double>(num_coordinates)) : 0.0;
  return out;
}

}  // namespace vic
