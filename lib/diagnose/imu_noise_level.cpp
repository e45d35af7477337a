#include "diagnose/imu_noise_level.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common/error.hpp"

namespace vic {

ImuNoiseLevel measure_imu_noise_level(const Dataset& dataset, int64_t t_begin_ns, int64_t t_end_ns) {
  const std::string file = dataset.root.empty() ? std::string() : dataset.root + "/imu.yaml";
  if (!dataset.has_imu_noise) throw_bad_input(file, 0, "no IMU noise model (imu.yaml) to diagnose against");
  const ImuNoise& n = dataset.imu_noise;
  if (!(n.gyroscope_noise_density > 0.0) || !(n.accelerometer_noise_density > 0.0)) {
    throw_bad_input(file, 0, "the noise densities must be > 0 to diagnose against them");
  }
  const std::vector<ImuSample>& imu = dataset.imu;
  if (imu.size() < 3) throw_bad_input(file, 0, "fewer than three IMU samples");
  std::vector<int64_t> dts(imu.size() - 1);
  for (size_t i = 1; i < imu.size(); ++i) dts[i - 1] = imu[i].t_ns - imu[i - 1].t_ns;
  std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
  const double median_ns = static_cast<double>(dts[dts.size() / 2]);
  const double rate_hz = 1e9 / median_ns;
  // Discrete white-noise variance per sample (conventions: density sqrt(rate)).
  const double var_g = n.gyroscope_noise_density * n.gyroscope_noise_density * rate_hz;
  const double var_a = n.accelerometer_noise_density * n.accelerometer_noise_density * rate_hz;

  Eigen::Vector3d sum_g = Eigen::Vector3d::Zero(), sum_a = Eigen::Vector3d::Zero();
  long count = 0;
  auto regular = [&](size_t i) {  // the interval (i - 1, i) is within 10 % of the median
    return std::abs(static_cast<double>(imu[i].t_ns - imu[i - 1].t_ns) - median_ns) <= 0.1 * median_ns;
  };
  for (size_t k = 1; k + 1 < imu.size(); ++k) {
    if (imu[k].t_ns < t_begin_ns || imu[k].t_ns > t_end_ns) continue;
    if (!regular(k) || !regular(k + 1)) continue;
    const Eigen::Vector3d dg = imu[k + 1].gyro - 2.0 * imu[k].gyro + imu[k - 1].gyro;
    const Eigen::Vector3d da = imu[k + 1].accel - 2.0 * imu[k].accel + imu[k - 1].accel;
    sum_g += dg.cwiseAbs2();
    sum_a += da.cwiseAbs2();
    ++count;
  }
  if (count < 100) {
    throw_bad_input(dataset.root.empty() ? std::string() : dataset.root + "/mav0/imu0/data.csv", 0,
                    "fewer than 100 regularly spaced IMU samples during the camera frames");
  }
  ImuNoiseLevel out;
  out.samples = count;
  const double N = static_cast<double>(count);
  out.gyro_ratio = sum_g / (6.0 * var_g * N);
  out.accel_ratio = sum_a / (6.0 * var_a * N);
  out.pooled_ratio = (out.gyro_ratio.sum() + out.accel_ratio.sum()) / 6.0;
  out.pooled_ratio_sigma = std::sqrt(35.0 / (54.0 * N));
  return out;
}

}  // namespace vic
