// The IMU's white-noise level measured from the raw samples, against the stated noise model.
//
// Over a few samples the motion of a hand-held calibration is smooth, so the second difference of a
// sensor axis, d_k = y_{k+1} - 2 y_k + y_{k-1}, holds the white noise alone: with n_k white of
// per-sample variance sigma^2 (sigma = density sqrt(rate), conventions "IMU model"), d_k is MA(2)
// with autocovariances gamma_0 = 6 sigma^2, gamma_1 = -4 sigma^2, gamma_2 = sigma^2. So
//   r = mean(d_k^2) / (6 sigma^2)
// estimates the squared noise scale s^2 (actual / stated density) and, for Gaussian noise,
//   Var[r] = 2 (gamma_0^2 + 2 gamma_1^2 + 2 gamma_2^2) / (36 sigma^4 N) = 35 / (9 N).
// The six axes pooled, r_bar = mean of the axes' r, Var[r_bar] = 35 / (54 N) (independent axes).
// The smooth motion's own second difference (|d^2 y / dt^2| dt^2) is what this neglects; at 200 Hz
// it is ~1e-4 of the noise variance for the simulator's motion.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "models/dataset.hpp"

namespace vic {

struct ImuNoiseLevel {
  long samples = 0;                             // N: second differences per axis
  Eigen::Vector3d gyro_ratio = Eigen::Vector3d::Zero();   // r per gyro axis
  Eigen::Vector3d accel_ratio = Eigen::Vector3d::Zero();  // r per accelerometer axis
  double pooled_ratio = 0.0;                    // r_bar
  double pooled_ratio_sigma = 0.0;              // sqrt(Var[r_bar]) at the null r_bar = 1
};

// Second differences of the samples stamped in [t_begin_ns, t_end_ns] whose two sample intervals
// are within 10 % of the median interval. Throws vic::Error(VIC_ERROR_BAD_INPUT) without a stated
// noise model or with fewer than 100 usable differences.
ImuNoiseLevel measure_imu_noise_level(const Dataset& dataset, int64_t t_begin_ns, int64_t t_end_ns);

}  // namespace vic
