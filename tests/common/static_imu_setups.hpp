// Simulated static IMU recordings shared by the noise-identification tests and benchmarks.
#pragma once

#include <cstdint>

#include "sim/static_imu.hpp"

namespace vic::test {

// EuRoC-like noise (ADIS16448), different on each axis so that the worst axis matters.
inline StaticImuConfig euroc_like_static_imu(double duration_s, uint64_t seed) {
  StaticImuConfig c;
  c.seed = seed;
  c.duration_s = duration_s;
  c.rate_hz = 200.0;
  c.gyro.noise_density << 1.6e-4, 1.7e-4, 1.8e-4;
  c.gyro.random_walk << 2.0e-5, 1.9e-5, 2.2e-5;
  c.gyro.initial_bias << 0.01, -0.02, 0.005;
  c.accel.noise_density << 2.0e-3, 2.1e-3, 1.9e-3;
  c.accel.random_walk << 3.0e-3, 2.5e-3, 3.5e-3;
  c.accel.initial_bias << 0.05, -0.1, 0.2;
  c.a_B << 0.3, -0.2, 9.8;
  return c;
}

}  // namespace vic::test
