#include "diagnose/residual_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace vic {
namespace {

// Pearson correlation of the paired samples (0 when either has no spread).
double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0.0 && syy > 0.0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

// Ljung & Box 1978: Q(m) = N (N + 2) sum_{l=1..m} r_l^2 / (N - l), r_l the lag-l autocorrelation.
double ljung_box(const std::vector<double>& s, int m) {
  const int N = static_cast<int>(s.size());
  if (N < 2) return 0.0;
  double mean = 0.0;
  for (double x : s) mean += x;
  mean /= N;
  double c0 = 0.0;
  for (double x : s) c0 += (x - mean) * (x - mean);
  if (!(c0 > 0.0)) return 0.0;
  double q = 0.0;
  for (int l = 1; l <= m && l < N; ++l) {
    double cl = 0.0;
    for (int k = l; k < N; ++k) cl += (s[k] - mean) * (s[k - l] - mean);
    const double r = cl / c0;
    q += r * r / (N - l);
  }
  return static_cast<double>(N) * (N + 2) * q;
}

// The IMU sample nearest t_ns (samples increasing).
const ImuSample& nearest_sample(const std::vector<ImuSample>& imu, int64_t t_ns) {
  auto it = std::lower_bound(imu.begin(), imu.end(), t_ns, [](const ImuSample& s, int64_t t) { return s.t_ns < t; });
  if (it == imu.end()) return imu.back();
  if (it != imu.begin() && t_ns - std::prev(it)->t_ns < it->t_ns - t_ns) return *std::prev(it);
  return *it;
}

}  // namespace

std::vector<std::pair<std::string, double>> scalar_statistics(const ResidualStatistics& s) {
  std::vector<std::pair<std::string, double>> out = {
      {"chi2_per_frame_mean", s.chi2_per_frame_mean},
      {"chi2_per_frame_std", s.chi2_per_frame_std},
      {"ljung_box_q_lag1", s.ljung_box_q[0]},
      {"ljung_box_q_lag5", s.ljung_box_q[1]},
      {"ljung_box_q_lag10", s.ljung_box_q[2]},
      {"corr_angular_rate", s.corr_angular_rate},
      {"corr_specific_force", s.corr_specific_force},
      {"corr_image_row", s.corr_image_row},
      {"region_bias_chi2", s.region_bias_chi2},
      {"imu_gyro_chi2", s.imu_gyro_chi2},
      {"imu_accel_chi2", s.imu_accel_chi2},
      {"imu_gyro_walk_chi2", s.imu_gyro_walk_chi2},
      {"imu_accel_walk_chi2", s.imu_accel_walk_chi2},
      {"imu_gyro_ljung_box_q_lag5", s.imu_gyro_ljung_box_q},
      {"imu_accel_ljung_box_q_lag5", s.imu_accel_ljung_box_q}};
  for (int a = 0; a < kSpectrumAxes; ++a) {
    for (int b = 0; b < kSpectrumBands; ++b) {
      out.emplace_back(std::string("band_power_") + kSpectrumAxisNames[a] + "_" + kSpectrumBandNames[b],
                       s.band_power[a][b]);
    }
  }
  return out;
}

ResidualStatistics residual_statistics(const Dataset& dataset, const CalibrationResult& fit) {
  if (!fit.details || fit.cameras.empty() || dataset.imu.empty() || dataset.cameras.empty()) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "residual statistics: the fit holds no residual details");
  }
  const ResidualDetails& d = *fit.details;
  const int F = static_cast<int>(d.frames.size());
  if (F < 12) throw Error(VIC_ERROR_INVALID_ARGUMENT, "residual statistics: fewer than 12 frames");
  const CameraModel& camera = *dataset.cameras[0].model;
  const double W = camera.width(), H = camera.height();
  const int64_t shift_ns = static_cast<int64_t>(std::llround(fit.cameras[0].timeshift_cam_imu * 1e9));

  std::vector<double> w_frame(F), f_frame(F);
  for (int k = 0; k < F; ++k) {
    const FrameStateEstimate& x = d.frames[k];
    const ImuSample& s = nearest_sample(dataset.imu, x.t_ns + shift_ns);
    w_frame[k] = (s.gyro - x.b_g).norm();
    f_frame[k] = (s.accel - x.b_a).norm();
  }

  ResidualStatistics out;
  out.frames = F;
  out.corners = static_cast<int>(d.corners.size());
  std::vector<double> chi2(F, 0.0), su(F, 0.0), sv(F, 0.0), n(F, 0.0);
  std::vector<double> e2, w, f, row;
  e2.reserve(d.corners.size());
  w.reserve(d.corners.size());
  f.reserve(d.corners.size());
  row.reserve(d.corners.size());
  Eigen::Matrix3d sum_du = Eigen::Matrix3d::Zero(), sum_dv = Eigen::Matrix3d::Zero();
  for (const CornerResidual& c : d.corners) {
    const double r2 = c.du * c.du + c.dv * c.dv;
    chi2[c.frame] += r2;
    su[c.frame] += c.du;
    sv[c.frame] += c.dv;
    n[c.frame] += 1.0;
    e2.push_back(r2);
    w.push_back(w_frame[c.frame]);
    f.push_back(f_frame[c.frame]);
    row.push_back(std::abs(c.v - 0.5 * (H - 1.0)));
    const int i = std::clamp(static_cast<int>(3.0 * (c.v + 0.5) / H), 0, 2);
    const int j = std::clamp(static_cast<int>(3.0 * (c.u + 0.5) / W), 0, 2);
    sum_du(i, j) += c.du;
    sum_dv(i, j) += c.dv;
    out.region_corners(i, j) += 1;
  }
  // Frames whose corners were all removed carry no residual: left out of the per-frame series.
  std::vector<double> c_k, s_u, s_v;
  for (int k = 0; k < F; ++k) {
    if (n[k] == 0.0) continue;
    c_k.push_back(chi2[k] / (2.0 * n[k]));
    s_u.push_back(su[k] / std::sqrt(n[k]));
    s_v.push_back(sv[k] / std::sqrt(n[k]));
  }
  double mean = 0.0;
  for (double x : c_k) mean += x;
  mean /= static_cast<double>(c_k.size());
  double var = 0.0;
  for (double x : c_k) var += (x - mean) * (x - mean);
  out.chi2_per_frame_mean = mean;
  out.chi2_per_frame_std = std::sqrt(var / static_cast<double>(c_k.size() - 1));
  for (int m = 0; m < 3; ++m) out.ljung_box_q[m] = ljung_box(s_u, kLjungBoxLags[m]) + ljung_box(s_v, kLjungBoxLags[m]);
  out.corr_angular_rate = correlation(e2, w);
  out.corr_specific_force = correlation(e2, f);
  out.corr_image_row = correlation(e2, row);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double nc = out.region_corners(i, j);
      if (nc == 0.0) continue;
      out.region_mean_du(i, j) = sum_du(i, j) / nc;
      out.region_mean_dv(i, j) = sum_dv(i, j) / nc;
      out.region_bias_chi2 += (sum_du(i, j) * sum_du(i, j) + sum_dv(i, j) * sum_dv(i, j)) / nc;
    }
  }

  // The inertial residuals per interval.
  const std::vector<ImuIntervalResidual>& imu = d.imu_intervals;
  out.imu_intervals = static_cast<int>(imu.size());
  std::array<std::vector<double>, 6> rows;  // gyro x, y, z, velocity x, y, z
  for (std::vector<double>& r : rows) r.reserve(imu.size());
  for (const ImuIntervalResidual& r : imu) {
    out.imu_gyro_chi2 += r.gyro_white.squaredNorm() / 3.0;
    out.imu_accel_chi2 += r.accel_white.squaredNorm() / 6.0;
    out.imu_gyro_walk_chi2 += r.gyro_bias_walk.squaredNorm() / 3.0;
    out.imu_accel_walk_chi2 += r.accel_bias_walk.squaredNorm() / 3.0;
    for (int i = 0; i < 3; ++i) {
      rows[i].push_back(r.gyro_white(i));
      rows[3 + i].push_back(r.accel_white(3 + i));
    }
  }
  if (!imu.empty()) {
    const double n_int = static_cast<double>(imu.size());
    out.imu_gyro_chi2 /= n_int;
    out.imu_accel_chi2 /= n_int;
    out.imu_gyro_walk_chi2 /= n_int;
    out.imu_accel_walk_chi2 /= n_int;
  }
  for (int i = 0; i < 3; ++i) {
    out.imu_gyro_ljung_box_q += ljung_box(rows[i], kImuLjungBoxLag);
    out.imu_accel_ljung_box_q += ljung_box(rows[3 + i], kImuLjungBoxLag);
  }
  out.band_power[0] = relative_band_powers(s_u);
  out.band_power[1] = relative_band_powers(s_v);
  for (int i = 0; i < 6; ++i) out.band_power[2 + i] = relative_band_powers(rows[i]);
  return out;
}

}  // namespace vic
