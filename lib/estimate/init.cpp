#include "estimate/init.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/error.hpp"
#include "math/horn.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

// The angular-rate signals must vary / the camera must rotate by more than this (rad/s, rms): well
// above the rate noise of camera-only poses (~0.01 rad/s for sub-pixel corners at 20 Hz).
constexpr double kMinRateVariation = 0.05;
constexpr double kMinRotationRate = 0.1;
constexpr double kMinSecondAxisRate = 0.03;
constexpr int kMinIntervals = 10;

// The integral of the linearly interpolated gyro signal from the first sample to t.
class GyroIntegral {
 public:
  explicit GyroIntegral(const ImuIntegrator& imu) : imu_(imu) {
    const int n = imu.num_samples();
    prefix_.resize(n);
    prefix_[0].setZero();
    for (int i = 1; i < n; ++i) {
      prefix_[i] = prefix_[i - 1] + 0.5 * (imu.time(i) - imu.time(i - 1)) * (imu.gyro(i - 1) + imu.gyro(i));
    }
    t_.resize(n);
    for (int i = 0; i < n; ++i) t_[i] = imu.time(i);
  }
  // *hint: a segment index to start the search from (updated), for increasing t.
  Eigen::Vector3d at(double t, int* hint) const {
    const int n = static_cast<int>(t_.size());
    int j = std::clamp(*hint, 0, n - 2);
    while (j + 2 < n && t_[j + 1] <= t) ++j;
    while (j > 0 && t_[j] > t) --j;
    *hint = j;
    const double span = t_[j + 1] - t_[j];
    const double tau = t - t_[j];
    return prefix_[j] + tau * imu_.gyro(j) + (0.5 * tau * tau / span) * (imu_.gyro(j + 1) - imu_.gyro(j));
  }

 private:
  const ImuIntegrator& imu_;
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> prefix_;
};

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0.0, mb = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

double rms_variation(const std::vector<double>& a) {
  double m = 0.0;
  for (double x : a) m += x;
  m /= static_cast<double>(a.size());
  double s = 0.0;
  for (double x : a) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(a.size()));
}

std::string fmt(double x, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace

std::vector<CameraRotationInterval> camera_rotation_intervals(const std::vector<double>& t,
                                                              const std::vector<Eigen::Matrix3d>& R_T_C,
                                                              double max_dt) {
  std::vector<CameraRotationInterval> out;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const double dt = t[k + 1] - t[k];
    if (!(dt > 0.0) || dt > max_dt) continue;
    CameraRotationInterval r;
    r.t0 = t[k];
    r.t1 = t[k + 1];
    r.theta_C = Log(R_T_C[k].transpose() * R_T_C[k + 1]);
    out.push_back(r);
  }
  return out;
}

TimeshiftEstimate estimate_timeshift(const ImuIntegrator& imu, const std::vector<CameraRotationInterval>& intervals,
                                     double range) {
  // Intervals that the IMU covers at every shift of the search.
  std::vector<const CameraRotationInterval*> used;
  for (const CameraRotationInterval& r : intervals) {
    if (r.t0 - range >= imu.t_first() && r.t1 + range <= imu.t_last()) used.push_back(&r);
  }
  if (static_cast<int>(used.size()) < kMinIntervals) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE,
                "timeshift: only " + std::to_string(used.size()) + " camera intervals lie " + fmt(range) +
                    " s inside the IMU's time span, too few to find the time shift; record the IMU longer "
                    "than the camera or fix the time shift");
  }
  std::vector<double> cam(used.size()), gyr(used.size());
  for (size_t i = 0; i < used.size(); ++i) cam[i] = used[i]->theta_C.norm() / (used[i]->t1 - used[i]->t0);
  if (rms_variation(cam) < kMinRateVariation) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE,
                "timeshift: the camera's angular rate hardly varies (rms variation " + fmt(rms_variation(cam)) +
                    " rad/s); rotate the sensor back and forth, or fix the time shift");
  }
  const GyroIntegral integral(imu);
  auto correlation_at = [&](double shift) {
    int hint0 = 0, hint1 = 0;
    for (size_t i = 0; i < used.size(); ++i) {
      gyr[i] = (integral.at(used[i]->t1 + shift, &hint1) - integral.at(used[i]->t0 + shift, &hint0)).norm() /
               (used[i]->t1 - used[i]->t0);
    }
    return pearson(cam, gyr);
  };
  // Coarse grid over the whole range, then a fine grid around its best point.
  const int coarse = static_cast<int>(std::floor(range / kTimeshiftCoarseStep + 1e-9));
  int best_coarse = -coarse;
  double best_corr = -2.0;
  for (int s = -coarse; s <= coarse; ++s) {
    const double c = correlation_at(s * kTimeshiftCoarseStep);
    if (c > best_corr) {
      best_corr = c;
      best_coarse = s;
    }
  }
  if (best_coarse == -coarse || best_coarse == coarse) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE,
                "timeshift: the camera and gyro rates correlate best at the edge of the +-" + fmt(range) +
                    " s search range (correlation " + fmt(best_corr) +
                    "); the shift is larger than that, or the two streams do not record the same motion");
  }
  const int fine = static_cast<int>(std::lround(kTimeshiftCoarseStep / kTimeshiftGridStep));
  const double centre = best_coarse * kTimeshiftCoarseStep;
  std::vector<double> corr(2 * fine + 1);
  for (int s = -fine; s <= fine; ++s) corr[s + fine] = correlation_at(centre + s * kTimeshiftGridStep);
  const int best = static_cast<int>(std::max_element(corr.begin(), corr.end()) - corr.begin());
  // Parabola through the best fine-grid point and its neighbours.
  const double ym = corr[std::max(best - 1, 0)], y0 = corr[best], yp = corr[std::min(best + 1, 2 * fine)];
  const double denom = ym - 2.0 * y0 + yp;
  const double offset = denom < 0.0 ? std::clamp(0.5 * (ym - yp) / denom, -0.5, 0.5) : 0.0;
  TimeshiftEstimate out;
  out.timeshift = centre + (best - fine + offset) * kTimeshiftGridStep;
  out.correlation = y0;
  out.intervals = static_cast<int>(used.size());
  return out;
}

RotationEstimate estimate_rotation(const ImuIntegrator& imu, const std::vector<CameraRotationInterval>& intervals,
                                   double timeshift) {
  std::vector<Eigen::Vector3d> rate_C, rate_B;
  const ImuIntrinsics ideal;
  const NavState origin;
  for (const CameraRotationInterval& r : intervals) {
    ImuPrediction pred;
    if (!imu.integrate(r.t0 + timeshift, r.t1 + timeshift, origin, ideal, Eigen::Vector3d::Zero(), ImuIntegrator::Jacobians::kNone, &pred)) {
      continue;
    }
    const double dt = r.t1 - r.t0;
    rate_C.push_back(r.theta_C / dt);
    rate_B.push_back(Log(pred.end.R_T_B) / dt);
  }
  const int n = static_cast<int>(rate_C.size());
  if (n < kMinIntervals) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE, "extrinsic_rotation: only " + std::to_string(n) +
                                              " camera intervals are covered by the IMU; record the IMU "
                                              "during the camera frames");
  }
  Eigen::Vector3d mean_C = Eigen::Vector3d::Zero(), mean_B = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    mean_C += rate_C[i];
    mean_B += rate_B[i];
  }
  mean_C /= n;
  mean_B /= n;
  Eigen::Matrix3Xd v_C(3, n), v_B(3, n);
  Eigen::Matrix3d cov_C = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    v_C.col(i) = rate_C[i] - mean_C;
    v_B.col(i) = rate_B[i] - mean_B;
    cov_C += v_C.col(i) * v_C.col(i).transpose() / n;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov_C);
  RotationEstimate out;
  out.rate_rms_C = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
  out.pairs = n;
  if (out.rate_rms_C(0) < kMinRotationRate) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE,
                "extrinsic_rotation: the camera does not rotate (rms angular rate " + fmt(out.rate_rms_C(0)) +
                    " rad/s); rotate the sensor about at least two axes, or fix the camera-IMU rotation");
  }
  if (out.rate_rms_C(1) < kMinSecondAxisRate) {
    const Eigen::Vector3d axis = eig.eigenvectors().col(2);
    throw Error(VIC_ERROR_NOT_OBSERVABLE,
                "extrinsic_rotation: the camera rotates about one axis only (camera axis (" + fmt(axis.x(), 2) + ", " +
                    fmt(axis.y(), 2) + ", " + fmt(axis.z(), 2) + "), rms rate about the others " +
                    fmt(out.rate_rms_C(1)) +
                    " rad/s); rotate the sensor about a second axis, or fix the camera-IMU rotation");
  }
  const HornResult horn = horn_rotation(v_C, v_B);  // Hol 2010 Theorem 1
  out.R_C_B = horn.R_a_b;
  out.relative_gap = horn.relative_gap;
  out.b_g = mean_B - out.R_C_B.transpose() * mean_C;
  return out;
}

}  // namespace vic
