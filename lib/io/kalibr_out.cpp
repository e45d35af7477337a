#include "io/kalibr_out.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "common/error.hpp"
#include "estimate/batch_factors.hpp"
#include "estimate/imu_integration.hpp"
#include "io/atomic_file.hpp"
#include "io/kalibr_yaml.hpp"
#include "io/number_format.hpp"
#include "io/yaml_file.hpp"

namespace vic {
namespace {

// The topics kalibr_bagcreater gives a EuRoC folder's streams (Kalibr needs a camchain's rostopic).
std::string camera_topic(const std::string& camera_name) { return "/" + camera_name + "/image_raw"; }
constexpr const char* kImuTopic = "/imu0";

bool is_lower_triangular(const Eigen::Matrix3d& M) { return M(0, 1) == 0.0 && M(0, 2) == 0.0 && M(1, 2) == 0.0; }

bool is_calibrated(const ImuIntrinsics& imu) {
  return imu.S_g == Eigen::Matrix3d::Identity() && imu.S_a == Eigen::Matrix3d::Identity() &&
         imu.T_g == Eigen::Matrix3d::Zero();
}

std::shared_ptr<const CameraModel> camera_model_of(const CameraCalibration& camera, const Dataset& dataset) {
  if (camera.camera) return camera.camera;
  for (const CameraStream& stream : dataset.cameras) {
    if (stream.name == camera.name && stream.model) return stream.model;
  }
  throw Error(VIC_ERROR_INVALID_ARGUMENT,
              "Kalibr output: no intrinsics for " + camera.name + " (neither in the result nor in the dataset)");
}

void require_outputs(const CalibrationResult& result, const Dataset& dataset) {
  if (result.cameras.empty()) throw Error(VIC_ERROR_INVALID_ARGUMENT, "Kalibr output: the result has no camera");
  if (!dataset.has_imu_noise) throw Error(VIC_ERROR_INVALID_ARGUMENT, "Kalibr output: the dataset has no IMU noise");
}

Eigen::Matrix4d inverse_transform(const Eigen::Matrix4d& T) {
  Eigen::Matrix4d inverse = Eigen::Matrix4d::Identity();
  inverse.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>().transpose();
  inverse.topRightCorner<3, 1>() = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  return inverse;
}

// --- YAML output ---------------------------------------------------------------------------------

void emit_matrix(YAML::Emitter& out, const char* key, const Eigen::MatrixXd& M) {
  out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index c = 0; c < M.cols(); ++c) out << format_yaml_double(M(r, c));
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

void emit_number(YAML::Emitter& out, const char* key, double value) {
  out << YAML::Key << key << YAML::Value << format_yaml_double(value);
}

// --- text output ---------------------------------------------------------------------------------

std::string text_matrix(const Eigen::MatrixXd& M, const std::string& indent) {
  std::string out;
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    out += indent + (r == 0 ? "[[" : " [");
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      if (c > 0) out += ", ";
      append_double(out, M(r, c));
    }
    out += r + 1 == M.rows() ? "]]\n" : "]\n";
  }
  return out;
}

std::string text_vector(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    append_double(out, v[i]);
  }
  return out + "]";
}

std::string num(double value) { return format_double(value); }

// Kalibr's "mean M, median D, std: S" of a set of error norms (numpy's mean, median of the middle
// two for an even count, and population standard deviation).
std::string norm_statistics(std::vector<double> norms) {
  const size_t n = norms.size();
  double mean = 0.0;
  for (double x : norms) mean += x;
  mean /= static_cast<double>(n);
  double sum_sq = 0.0;
  for (double x : norms) sum_sq += (x - mean) * (x - mean);
  std::sort(norms.begin(), norms.end());
  const double median = n % 2 == 1 ? norms[n / 2] : 0.5 * (norms[n / 2 - 1] + norms[n / 2]);
  return "mean " + num(mean) + ", median " + num(median) + ", std: " + num(std::sqrt(sum_sq / static_cast<double>(n)));
}

Eigen::Matrix3d matrix3(const YamlFile& file, const YamlValue& value) {
  const std::vector<YamlValue> rows = file.elements(value);
  if (rows.size() != 3) file.fail(value, "expected 3 rows of 3 numbers");
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    const std::vector<double> row = file.as_doubles(rows[r]);
    if (row.size() != 3) file.fail(rows[r], "expected 3 numbers");
    for (int c = 0; c < 3; ++c) M(r, c) = row[c];
  }
  return M;
}

// A frame state of the residual details in the estimator's navigation frame T (imu_integration.hpp).
NavState nav_state_in_target(const FrameStateEstimate& f, const Eigen::Matrix3d& R_T_W) {
  NavState x;
  x.R_T_B = R_T_W * f.R_W_B;
  x.p_T_B = R_T_W * f.p_W_B;
  x.v_T_B = R_T_W * f.v_W_B;
  x.b_g = f.b_g;
  x.b_a = f.b_a;
  return x;
}

// One integration step of an interval (kalibr_imu_sample_errors).
struct IntegrationStep {
  Eigen::Matrix<double, 9, 15> Phi;                             // d nav(end of step) / d(nav, b_g, b_a)(start)
  Eigen::Matrix<double, 9, 6> G = Eigen::Matrix<double, 9, 6>::Zero();  // d e_k / d(n_g, n_a) of the step
  double h = 0.0;
  int sample = 0;                                               // the measured sample whose window holds it
};

}  // namespace

KalibrImuSampleErrors kalibr_imu_sample_errors(const CalibrationResult& result, const Dataset& dataset) {
  if (!result.details || result.details->frames.size() < 2 || result.cameras.size() != 1) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                "Kalibr output: per-sample IMU errors need the batch-ml residual details of one camera");
  }
  if (!dataset.has_imu_noise || dataset.imu.size() < 2) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "Kalibr output: per-sample IMU errors need the dataset's IMU samples and noise");
  }
  const ResidualDetails& details = *result.details;
  const ImuNoise& noise = dataset.imu_noise;
  const int64_t t0_ns = dataset.imu.front().t_ns;
  const ImuIntegrator integrator(dataset.imu, t0_ns, noise);
  const Eigen::Matrix3d R_T_W = details.R_W_T.transpose();
  const Eigen::Vector3d& g_T = result.gravity_target;
  const double timeshift = result.cameras[0].timeshift_cam_imu;
  auto imu_time = [&](int64_t t_cam_ns) { return 1e-9 * static_cast<double>(t_cam_ns - t0_ns) + timeshift; };
  const int n_measured = static_cast<int>(dataset.imu.size());
  std::vector<double> t_measured(n_measured);
  for (int l = 0; l < n_measured; ++l) t_measured[l] = 1e-9 * static_cast<double>(dataset.imu[l].t_ns - t0_ns);
  // The measured sample nearest to t (whose window, between the midpoints to its neighbours, holds t).
  auto nearest_sample = [&](double t) {
    const int above = static_cast<int>(std::lower_bound(t_measured.begin(), t_measured.end(), t) - t_measured.begin());
    if (above == 0) return 0;
    if (above == n_measured) return n_measured - 1;
    return t - t_measured[above - 1] <= t_measured[above] - t ? above - 1 : above;
  };
  Eigen::Matrix<double, 6, 1> variance_density;  // sigma^2 of (n_g, n_a)
  variance_density << Eigen::Vector3d::Constant(noise.gyroscope_noise_density * noise.gyroscope_noise_density),
      Eigen::Vector3d::Constant(noise.accelerometer_noise_density * noise.accelerometer_noise_density);

  // Per measured sample: sum over its window's steps of sigma^2 G_j^T C^-1 e, and the length covered.
  std::vector<Eigen::Matrix<double, 6, 1>> window_sum(n_measured, Eigen::Matrix<double, 6, 1>::Zero());
  std::vector<double> window_length(n_measured, 0.0);
  std::vector<IntegrationStep> steps;
  int node = 0;  // the first refined sample after the current step's start
  const int n_nodes = integrator.num_samples();
  for (size_t k = 1; k < details.frames.size(); ++k) {
    const NavState prev = nav_state_in_target(details.frames[k - 1], R_T_W);
    const NavState cur = nav_state_in_target(details.frames[k], R_T_W);
    const double t_a = imu_time(details.frames[k - 1].t_ns), t_b = imu_time(details.frames[k].t_ns);
    // Forward over the integrator's nodes: t_a, the refined samples inside (t_a, t_b), t_b.
    steps.clear();
    while (node < n_nodes && integrator.time(node) <= t_a) ++node;
    NavState x = prev;
    ImuPrediction step_prediction;
    for (double t = t_a; t < t_b;) {
      const double t_next = node < n_nodes && integrator.time(node) < t_b ? integrator.time(node++) : t_b;
      if (!integrator.integrate(t, t_next, x, result.imu, g_T, ImuIntegrator::Jacobians::kState, &step_prediction)) {
        throw Error(VIC_ERROR_INVALID_ARGUMENT,
                    "Kalibr output: the dataset's IMU samples do not span the result's frames");
      }
      IntegrationStep s;
      s.Phi = step_prediction.Phi_nav;
      s.h = t_next - t;
      s.sample = nearest_sample(0.5 * (t + t_next));
      steps.push_back(s);
      x = step_prediction.end;
      t = t_next;
    }
    // The interval's residual (Nikolic 2016 eq. 21) at the estimate, against the chained prediction.
    ImuPrediction prediction;
    prediction.end = x;
    prediction.dt = t_b - t_a;
    Vector15d e;
    inertial_residual(prev, cur, prediction, Eigen::Matrix<double, 3, 2>::Zero(), &e, nullptr);
    // Backward: P = d nav(t_b) / d nav(end of step j), G_j = P B_j with B_j the step's bias columns.
    // The noise that makes the prediction meet frame k solves M G n = e with M = d e / d nav(t_b) =
    // diag(Jr^-1(e_theta), I) (d Log(R_k R^T Exp(-d)) = -Jr^-1 d); M drops out of the MAP estimate,
    // (M G)^T (M C M^T)^-1 e = G^T C^-1 M^-1 e and M^-1 e = e as Jr(e_theta) e_theta = e_theta.
    Eigen::Matrix<double, 9, 9> P = Eigen::Matrix<double, 9, 9>::Identity();
    Eigen::Matrix<double, 9, 9> C = Eigen::Matrix<double, 9, 9>::Zero();
    for (auto s = steps.rbegin(); s != steps.rend(); ++s) {
      s->G.noalias() = P * s->Phi.rightCols<6>();  // a bias held over the step alone = the step's noise
      C.noalias() += s->G * (variance_density / s->h).asDiagonal() * s->G.transpose();
      P = (P * s->Phi.leftCols<9>()).eval();
    }
    const Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt(C);
    if (llt.info() != Eigen::Success) {
      throw Error(VIC_ERROR_INVALID_ARGUMENT, "Kalibr output: an interval's inertial noise covariance is singular");
    }
    const Eigen::Matrix<double, 9, 1> C_inv_e = llt.solve(e.head<9>());
    for (const IntegrationStep& s : steps) {
      window_sum[s.sample].noalias() += variance_density.cwiseProduct(s.G.transpose() * C_inv_e);
      window_length[s.sample] += s.h;
    }
  }

  KalibrImuSampleErrors out;
  const double t_first = imu_time(details.frames.front().t_ns), t_last = imu_time(details.frames.back().t_ns);
  for (int l = 0; l < n_measured; ++l) {
    if (t_measured[l] < t_first || t_measured[l] > t_last || !(window_length[l] > 0.0)) continue;
    const Eigen::Matrix<double, 6, 1> mean = window_sum[l] / window_length[l];
    out.t_ns.push_back(dataset.imu[l].t_ns);
    out.gyro.push_back(mean.head<3>());
    out.accel.push_back(mean.tail<3>());
  }
  return out;
}

KalibrImuIntrinsics kalibr_imu_intrinsics(const ImuIntrinsics& imu) {
  if (!is_lower_triangular(imu.S_g)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "Kalibr output: S_g is not lower triangular");
  }
  if (!(imu.S_a.determinant() > 0.0)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "Kalibr output: S_a has a determinant <= 0");
  }
  // S_a^T = Q_qr R_qr (Householder QR), so S_a = R_qr^T Q_qr^T: lower triangular times orthogonal.
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(imu.S_a.transpose());
  const Eigen::Matrix3d R_qr = qr.matrixQR().triangularView<Eigen::Upper>();
  const Eigen::Matrix3d Q_qr = qr.householderQ();
  Eigen::Matrix3d L = R_qr.transpose();
  Eigen::Matrix3d Q = Q_qr.transpose();
  // A positive diagonal of L (S_a = L D D Q with D = diag(+-1)); then det Q = det S_a / prod(L_ii) > 0.
  for (int i = 0; i < 3; ++i) {
    if (L(i, i) < 0.0) {
      L.col(i) = -L.col(i);
      Q.row(i) = -Q.row(i);
    }
  }
  L(0, 1) = L(0, 2) = L(1, 2) = 0.0;  // +0 where a flipped column made -0
  KalibrImuIntrinsics kalibr;
  kalibr.M_accel = L;
  kalibr.C_gyro_i = Q.transpose();  // R_i_B = Q, C_gyro_i = R_B_i
  kalibr.M_gyro = imu.S_g;
  kalibr.A = imu.T_g;
  return kalibr;
}

ImuIntrinsics imu_intrinsics_from_kalibr(const KalibrImuIntrinsics& kalibr) {
  ImuIntrinsics imu;
  imu.S_g = kalibr.M_gyro;
  imu.T_g = kalibr.A;
  imu.S_a = kalibr.M_accel * kalibr.C_gyro_i.transpose();
  return imu;
}

Eigen::Matrix4d kalibr_T_cam_imu(const Eigen::Matrix4d& T_cam_imu, const KalibrImuIntrinsics& kalibr) {
  Eigen::Matrix4d T_cam_i = T_cam_imu;
  T_cam_i.topLeftCorner<3, 3>() = T_cam_imu.topLeftCorner<3, 3>() * kalibr.C_gyro_i;  // R_cam_B R_B_i
  return T_cam_i;
}

Eigen::Matrix4d T_cam_imu_from_kalibr(const Eigen::Matrix4d& kalibr_T_cam_i, const KalibrImuIntrinsics& kalibr) {
  Eigen::Matrix4d T_cam_B = kalibr_T_cam_i;
  T_cam_B.topLeftCorner<3, 3>() = kalibr_T_cam_i.topLeftCorner<3, 3>() * kalibr.C_gyro_i.transpose();
  return T_cam_B;
}

KalibrImuFile read_kalibr_imu_file(const std::string& path) {
  const YamlFile file(path);
  file.entries(file.root());
  const YamlValue imu0 = file.require(file.root(), "imu0");
  file.entries(imu0);
  KalibrImuFile out;
  out.noise.gyroscope_noise_density = file.as_positive(file.require(imu0, "gyroscope_noise_density"));
  out.noise.gyroscope_random_walk = file.as_positive(file.require(imu0, "gyroscope_random_walk"));
  out.noise.accelerometer_noise_density = file.as_positive(file.require(imu0, "accelerometer_noise_density"));
  out.noise.accelerometer_random_walk = file.as_positive(file.require(imu0, "accelerometer_random_walk"));
  out.noise.update_rate = file.as_positive(file.require(imu0, "update_rate"));
  if (const std::optional<YamlValue> offset = file.find(imu0, "time_offset")) out.time_offset = file.as_double(*offset);
  const YamlValue model = file.require(imu0, "model");
  out.model = file.as_string(model);
  if (out.model == "scale-misalignment") {
    const YamlValue accelerometers = file.require(imu0, "accelerometers");
    const YamlValue gyroscopes = file.require(imu0, "gyroscopes");
    out.intrinsics.M_accel = matrix3(file, file.require(accelerometers, "M"));
    const YamlValue M_gyro = file.require(gyroscopes, "M");
    out.intrinsics.M_gyro = matrix3(file, M_gyro);
    if (!is_lower_triangular(out.intrinsics.M_gyro)) file.fail(M_gyro, "not lower triangular");
    out.intrinsics.A = matrix3(file, file.require(gyroscopes, "A"));
    const YamlValue C = file.require(gyroscopes, "C_gyro_i");
    out.intrinsics.C_gyro_i = matrix3(file, C);
    const Eigen::Matrix3d& R = out.intrinsics.C_gyro_i;
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0.0) {
      file.fail(C, "not a rotation matrix (orthonormal with det +1)");
    }
  } else if (out.model != "calibrated") {
    file.fail(model, "unsupported IMU model '" + out.model + "' (expected calibrated or scale-misalignment)");
  }
  return out;
}

std::string kalibr_camchain_imucam_yaml(const CalibrationResult& result, const Dataset& dataset) {
  require_outputs(result, dataset);
  const KalibrImuIntrinsics kalibr = kalibr_imu_intrinsics(result.imu);
  std::vector<CamchainCamera> cameras;
  for (size_t n = 0; n < result.cameras.size(); ++n) {
    const CameraCalibration& c = result.cameras[n];
    CamchainCamera camera;
    camera.name = "cam" + std::to_string(n);
    camera.model = camera_model_of(c, dataset);
    camera.T_cam_imu = kalibr_T_cam_imu(c.T_cam_imu, kalibr);
    if (n > 0) camera.T_cn_cnm1 = c.T_cam_imu * inverse_transform(result.cameras[n - 1].T_cam_imu);
    camera.timeshift_cam_imu = c.timeshift_cam_imu;
    camera.cam_overlaps = std::vector<int>();
    camera.rostopic = camera_topic(c.name);
    cameras.push_back(std::move(camera));
  }
  return camchain_yaml(cameras);
}

std::string kalibr_imu_yaml(const CalibrationResult& result, const Dataset& dataset) {
  require_outputs(result, dataset);
  const KalibrImuIntrinsics kalibr = kalibr_imu_intrinsics(result.imu);
  const ImuNoise& noise = dataset.imu_noise;
  // Keys sorted as Kalibr's yaml.dump writes them.
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "imu0" << YAML::Value << YAML::BeginMap;
  emit_matrix(out, "T_i_b", Eigen::Matrix4d::Identity());
  emit_number(out, "accelerometer_noise_density", noise.accelerometer_noise_density);
  emit_number(out, "accelerometer_random_walk", noise.accelerometer_random_walk);
  const bool calibrated = is_calibrated(result.imu);
  if (!calibrated) {
    out << YAML::Key << "accelerometers" << YAML::Value << YAML::BeginMap;
    emit_matrix(out, "M", kalibr.M_accel);
    out << YAML::EndMap;
  }
  emit_number(out, "gyroscope_noise_density", noise.gyroscope_noise_density);
  emit_number(out, "gyroscope_random_walk", noise.gyroscope_random_walk);
  if (!calibrated) {
    out << YAML::Key << "gyroscopes" << YAML::Value << YAML::BeginMap;
    emit_matrix(out, "A", kalibr.A);
    emit_matrix(out, "C_gyro_i", kalibr.C_gyro_i);
    emit_matrix(out, "M", kalibr.M_gyro);
    out << YAML::EndMap;
  }
  out << YAML::Key << "model" << YAML::Value << (calibrated ? "calibrated" : "scale-misalignment");
  out << YAML::Key << "rostopic" << YAML::Value << kImuTopic;
  emit_number(out, "time_offset", 0.0);
  emit_number(out, "update_rate", noise.update_rate);
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string kalibr_results_text(const CalibrationResult& result, const Dataset& dataset) {
  require_outputs(result, dataset);
  const KalibrImuIntrinsics kalibr = kalibr_imu_intrinsics(result.imu);
  const ImuNoise& noise = dataset.imu_noise;
  const bool calibrated = is_calibrated(result.imu);
  std::ostringstream out;
  // Per corner, Kalibr reports the mean, median and std of |e| (px) and of sqrt(e^T R^-1 e) =
  // |e| / sigma_px; per IMU sample, of |e| (measured minus predicted) and of |e| / sigma_d with
  // Kalibr's discrete noise sigma_d = density x sqrt(update_rate). With the residual details (batch-ml,
  // one camera) the lines are Kalibr's, the IMU samples' errors those of kalibr_imu_sample_errors.
  // Without them vic has per-axis RMS figures for the corners only, so the corner lines give the RMS
  // of the same norms (sqrt(2) x the per-axis reprojection RMS, sqrt(2 x the visual cost per row))
  // and the IMU lines say that they are not available.
  const bool with_details = result.details && result.cameras.size() == 1;
  std::vector<double> normalized_norms, px_norms;
  std::vector<double> gyro_norms, gyro_normalized, accel_norms, accel_normalized;
  if (with_details) {
    for (const CornerResidual& c : result.details->corners) {
      normalized_norms.push_back(std::hypot(c.du, c.dv));
      px_norms.push_back(normalized_norms.back() * result.pixel_sigma_px);
    }
  }
  if (with_details && result.details->frames.size() >= 2) {
    const KalibrImuSampleErrors imu_errors = kalibr_imu_sample_errors(result, dataset);
    const double sqrt_rate = std::sqrt(noise.update_rate);
    for (size_t l = 0; l < imu_errors.t_ns.size(); ++l) {
      gyro_norms.push_back(imu_errors.gyro[l].norm());
      gyro_normalized.push_back(gyro_norms.back() / (noise.gyroscope_noise_density * sqrt_rate));
      accel_norms.push_back(imu_errors.accel[l].norm());
      accel_normalized.push_back(accel_norms.back() / (noise.accelerometer_noise_density * sqrt_rate));
    }
  }
  auto imu_statistics = [](const std::vector<double>& norms) {
    return norms.empty() ? std::string("n/a (per-sample errors need the batch-ml residual details)")
                         : norm_statistics(norms);
  };
  out << "Calibration results\n===================\n";
  out << "Normalized Residuals\n----------------------------\n";
  for (size_t n = 0; n < result.cameras.size(); ++n) {
    out << "Reprojection error (cam" << n << "):     "
        << (normalized_norms.empty() ? "rms " + num(std::sqrt(2.0 * result.visual_normalized_cost))
                                     : norm_statistics(normalized_norms))
        << "\n";
  }
  out << "Gyroscope error (imu0):        " << imu_statistics(gyro_normalized) << "\n";
  out << "Accelerometer error (imu0):    " << imu_statistics(accel_normalized) << "\n\n";
  out << "Residuals\n----------------------------\n";
  for (size_t n = 0; n < result.cameras.size(); ++n) {
    out << "Reprojection error (cam" << n << ") [px]:     "
        << (px_norms.empty() ? "rms " + num(std::sqrt(2.0) * result.reprojection_rms_px) : norm_statistics(px_norms))
        << "\n";
  }
  out << "Gyroscope error (imu0) [rad/s]:     " << imu_statistics(gyro_norms) << "\n";
  out << "Accelerometer error (imu0) [m/s^2]: " << imu_statistics(accel_norms) << "\n";

  for (size_t n = 0; n < result.cameras.size(); ++n) {
    const CameraCalibration& c = result.cameras[n];
    const Eigen::Matrix4d T_ci = kalibr_T_cam_imu(c.T_cam_imu, kalibr);
    out << "\nTransformation (cam" << n << "):\n-----------------------\n";
    out << "T_ci:  (imu0 to cam" << n << "): \n" << text_matrix(T_ci, "");
    out << "\nT_ic:  (cam" << n << " to imu0): \n" << text_matrix(inverse_transform(T_ci), "");
    out << "\ntimeshift cam" << n << " to imu0: [s] (t_imu = t_cam + shift)\n" << num(c.timeshift_cam_imu) << "\n\n";
  }
  if (result.cameras.size() > 1) {
    out << "Baselines:\n----------\n";
    for (size_t n = 0; n + 1 < result.cameras.size(); ++n) {
      const Eigen::Matrix4d T = result.cameras[n + 1].T_cam_imu * inverse_transform(result.cameras[n].T_cam_imu);
      out << "Baseline (cam" << n << " to cam" << n + 1 << "): \n" << text_matrix(T, "");
      out << "baseline norm:  " << num(T.topRightCorner<3, 1>().norm()) << " [m]\n\n";
    }
  }
  out << "\nGravity vector in target coords: [m/s^2]\n" << text_vector(result.gravity_target) << "\n\n\n";

  out << "Calibration configuration\n=========================\n\n";
  for (size_t n = 0; n < result.cameras.size(); ++n) {
    const CameraModel& model = *camera_model_of(result.cameras[n], dataset);
    const Eigen::VectorXd& params = model.params();
    const int n_intrinsics = model.num_intrinsics();
    out << "cam" << n << "\n-----\n";
    out << "  Camera model: " << model.camera_model_name() << "\n";
    out << "  Intrinsics: " << text_vector(params.head(n_intrinsics)) << "\n";
    out << "  Distortion model: " << model.distortion_model_name() << "\n";
    out << "  Distortion coefficients: " << text_vector(params.tail(model.num_params() - n_intrinsics)) << "\n";
    out << "  Resolution: [" << model.width() << ", " << model.height() << "]\n";
    if (dataset.has_target) {
      const Target& t = dataset.target;
      if (t.type == VIC_TARGET_APRILGRID) {
        out << "  Type: aprilgrid\n  Tags: \n    Rows: " << t.rows << "\n    Cols: " << t.cols << "\n    Size: "
            << num(t.tag_size) << " [m]\n    Spacing " << num(t.tag_size * t.tag_spacing) << " [m]\n";
      } else {
        out << "  Type: checkerboard\n  Rows\n    Count: " << t.rows << "\n    Distance: " << num(t.row_spacing)
            << " [m]\n  Cols\n    Count: " << t.cols << "\n    Distance: " << num(t.col_spacing) << " [m]\n";
      }
    }
    out << "\n";
  }

  out << "\n\nIMU configuration\n=================\n\n";
  out << "IMU0:\n ----------------------------\n";
  out << "  Model: " << (calibrated ? "calibrated" : "scale-misalignment") << "\n";
  out << "  Update rate: " << num(noise.update_rate) << "\n";
  const double sqrt_rate = std::sqrt(noise.update_rate);
  out << "  Accelerometer:\n    Noise density: " << num(noise.accelerometer_noise_density)
      << " \n    Noise density (discrete): " << num(noise.accelerometer_noise_density * sqrt_rate)
      << " \n    Random walk: " << num(noise.accelerometer_random_walk) << "\n";
  out << "  Gyroscope:\n    Noise density: " << num(noise.gyroscope_noise_density)
      << "\n    Noise density (discrete): " << num(noise.gyroscope_noise_density * sqrt_rate)
      << " \n    Random walk: " << num(noise.gyroscope_random_walk) << "\n";
  out << "  T_ib (imu0 to imu0)\n" << text_matrix(Eigen::Matrix4d::Identity(), "    ");
  out << "  time offset with respect to IMU0: 0.0 [s]\n";
  if (!calibrated) {
    out << "  Gyroscope: \n    M:\n" << text_matrix(kalibr.M_gyro, "      ");
    out << "    A [(rad/s)/(m/s^2)]:\n" << text_matrix(kalibr.A, "      ");
    out << "    C_gyro_i:\n" << text_matrix(kalibr.C_gyro_i, "      ");
    out << "  Accelerometer: \n    M:\n" << text_matrix(kalibr.M_accel, "      ");
  }

  // What Kalibr's file lacks: vic's own terms (README "Kalibr outputs").
  out << "\n\nvic\n===\n\n";
  out << "backend: " << result.backend << ", IMU model: " << imu_model_name(result.imu_model) << ", "
      << (result.converged ? "converged" : "NOT converged") << " after " << result.iterations << " iterations\n";
  out << "reprojection RMS per axis [px]: " << num(result.reprojection_rms_px)
      << ", normalized cost: " << num(result.normalized_cost) << ", corner noise used [px]: "
      << num(result.pixel_sigma_px) << "\n";
  out << "inertial residuals over each frame interval: mean-rate RMS per axis [rad/s] "
      << num(result.imu_residuals.gyro_rms_rad_s) << ", mean specific-force RMS per axis [m/s^2] "
      << num(result.imu_residuals.accel_rms_m_s2) << ", normalized cost per residual row "
      << num(result.imu_residuals.normalized_cost) << "\n";
  out << "frames used: " << result.frames_used << ", frames dropped: " << result.frames_dropped
      << ", outliers removed: " << result.outliers_removed << "\n";
  for (size_t n = 0; n < result.cameras.size(); ++n) {
    const CameraCalibration& c = result.cameras[n];
    out << "\ncam" << n << " (" << c.name << ")\n";
    out << "  T_cam_imu (IMU frame = the gyroscope triad's, conventions):\n" << text_matrix(c.T_cam_imu, "    ");
    out << "  sigma_rotation_rad: " << text_vector(c.sigma_rotation_rad) << "\n";
    out << "  sigma_translation_m (of p_imu_cam): " << text_vector(c.sigma_translation_m) << "\n";
    out << "  sigma_timeshift_s: " << num(c.sigma_timeshift_s) << "\n";
  }
  out << "\nS_g:\n" << text_matrix(result.imu.S_g, "  ");
  out << "T_g [(rad/s)/(m/s^2)]:\n" << text_matrix(result.imu.T_g, "  ");
  out << "S_a:\n" << text_matrix(result.imu.S_a, "  ");
  out << "gyro_bias [rad/s] (mean): " << text_vector(result.gyro_bias) << "\n";
  out << "accel_bias [m/s^2] (mean): " << text_vector(result.accel_bias) << "\n";
  return out.str();
}

void write_kalibr_outputs(const CalibrationResult& result, const Dataset& dataset, const std::string& dir) {
  const std::string camchain = kalibr_camchain_imucam_yaml(result, dataset);
  const std::string imu = kalibr_imu_yaml(result, dataset);
  const std::string results = kalibr_results_text(result, dataset);
  make_directories(dir);
  write_file_atomic(dir + "/camchain-imucam.yaml", camchain);
  write_file_atomic(dir + "/imu.yaml", imu);
  write_file_atomic(dir + "/results-imucam.txt", results);
}

}  // namespace vic
