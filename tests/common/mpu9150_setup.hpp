// The simulated setup of the batch-ml tests and benchmarks (the batch-ml issue's acceptance 1).
#pragma once

#include <cstdint>

#include "sim/sim_config.hpp"

namespace vic::test {

// Nikolic 2016 Table II (MPU9150) noise, 400 Hz IMU, 20 Hz camera, a 3 ms shift; rotation 1.25 x the
// simulator's default amplitudes and frequencies (peak rates ~2 rad/s, as hand-held calibration
// sequences such as EuRoC's). With imu_intrinsics: IMU intrinsics of Table V's size (scales ~1e-2,
// misalignments ~1e-2 rad for the gyro, ~1e-5 rad for the accelerometer) and a small g-sensitivity;
// without, an ideal IMU.
inline SimConfig mpu9150_config(uint64_t seed, double duration_s, bool imu_intrinsics = true) {
  SimConfig c;
  c.seed = seed;
  c.duration_s = duration_s;
  c.imu_rate_hz = 400.0;
  c.camera_rate_hz = 20.0;
  c.timeshift_cam_imu = 0.003;
  c.imu_noise.gyroscope_noise_density = 8.94e-5;
  c.imu_noise.gyroscope_random_walk = 1.08e-5;
  c.imu_noise.accelerometer_noise_density = 2.24e-3;
  c.imu_noise.accelerometer_random_walk = 7.53e-5;
  c.imu_noise.update_rate = 400.0;
  if (imu_intrinsics) {
    c.S_g << 1.00218, 0.0, 0.0, -0.0163, 0.99023, 0.0, 0.00881, 0.00136, 1.00233;
    c.S_a << 0.99861, 0.0000353, -0.0000257, 0.0000027, 1.00619, 0.0000464, 0.0000115, -0.0000116, 1.00574;
    c.T_g << 2e-4, -1e-4, 3e-4, 1e-4, 2e-4, -2e-4, -3e-4, 1e-4, 1e-4;
  }
  c.trajectory.rotation_amplitude_rad *= 1.25;
  c.trajectory.rotation_frequency_hz *= 1.25;
  c.trajectory.position_frequency_hz *= 1.25;
  return c;
}

}  // namespace vic::test
