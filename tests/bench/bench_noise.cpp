// vic noise: speed on 2 h at 200 Hz (1.44 M samples x 6 axes; acceptance: <= 2 s on one core) and
// the Monte-Carlo accuracy and consistency on 30 min at 200 Hz over many seeds (acceptance: white
// noise within +-10 %, random walk within +-30 %, the truth inside the 95 % intervals in >= 90 %).
// Usage: bench_noise [SEEDS (default 30)] [SPEED_RUNS (default 3)]
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "estimate/allan.hpp"
#include "estimate/noise_identification.hpp"
#include "estimate/noise_local_level.hpp"
#include "io/atomic_file.hpp"
#include "io/euroc.hpp"
#include "io/number_format.hpp"
#include "sim/static_imu.hpp"
#include "static_imu_setups.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using vic::NoiseAxisEstimate;

double cpu_s() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Wall-clock and CPU time of f over `runs` runs (the machine may be shared: CPU time is the cost).
void report(const char* what, int runs, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    const Clock::time_point start = Clock::now();
    const double cpu_start = cpu_s();
    f();
    cpu.push_back(cpu_s() - cpu_start);
    wall.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  std::printf("  %-52s wall median %6.3f s, best %6.3f s | CPU median %6.3f s, best %6.3f s (%d runs)\n",
              what, wall[wall.size() / 2], wall.front(), cpu[cpu.size() / 2], cpu.front(), runs);
}

std::string imu_csv(const std::vector<vic::ImuSample>& imu) {
  std::string text =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  for (const vic::ImuSample& s : imu) {
    vic::append_int(text, s.t_ns);
    for (int i = 0; i < 3; ++i) {
      text += ',';
      vic::append_double(text, s.gyro[i]);
    }
    for (int i = 0; i < 3; ++i) {
      text += ',';
      vic::append_double(text, s.accel[i]);
    }
    text += '\n';
  }
  return text;
}

void speed(int runs) {
  std::printf("speed: 2 h at 200 Hz, EuRoC-like noise\n");
  const std::vector<vic::ImuSample> imu = vic::simulate_static_imu(vic::test::euroc_like_static_imu(7200.0, 1));
  const size_t n = imu.size();
  std::printf("  %zu samples x 6 axes\n", n);
  vic::NoiseIdentification result;
  report("identify_imu_noise (everything)", runs, [&] { result = vic::identify_imu_noise(imu, "sim"); });

  // Its main parts, on the 6 axes.
  std::vector<std::vector<double>> axes(6, std::vector<double>(n));
  for (size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      axes[i][k] = imu[k].gyro[i];
      axes[3 + i][k] = imu[k].accel[i];
    }
  }
  const std::vector<int64_t> m = vic::allan_cluster_sizes(n, 10);
  std::printf("  %zu cluster sizes (10 per decade, up to n / 2)\n", m.size());
  std::vector<double> theta, avar(m.size());
  report("  overlapping Allan variance, 6 axes", runs, [&] {
    for (const std::vector<double>& y : axes) vic::overlapping_allan_variance(y.data(), n, m, theta, avar.data());
  });
  report("  edf terms, all cluster sizes (shared by the axes)", runs, [&] {
    for (int64_t mi : m) (void)vic::allan_edf_terms(n, mi);
  });
  report("  local-level maximum likelihood, 6 axes", runs, [&] {
    for (int a = 0; a < 6; ++a) {
      const NoiseAxisEstimate& e = a < 3 ? result.gyro.axes[a] : result.accel.axes[a - 3];
      const double lambda = std::pow(e.allan.K / (e.allan.N * 200.0), 2.0);
      (void)vic::fit_local_level(axes[a].data(), n, lambda);
    }
  });

  // From the CSV file, as `vic noise` runs.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vic_bench_noise_" + std::to_string(::getpid()));
  const std::string csv = (dir / "data.csv").string();
  vic::write_file_atomic(csv, imu_csv(imu));
  std::printf("  CSV: %.1f MB\n", static_cast<double>(std::filesystem::file_size(csv)) / 1e6);
  report("load_imu_csv + identify_imu_noise", runs,
         [&] { result = vic::identify_imu_noise(vic::load_imu_csv(csv), csv); });
  std::filesystem::remove_all(dir);
}

struct Tally {
  int trials = 0, within = 0, covered = 0;
  std::vector<double> errors;  // |estimate / truth - 1|
  double z2 = 0.0;             // sum of (log(estimate / truth) / sd)^2
  void add(double estimate, double truth, const double ci[2], double tolerance) {
    ++trials;
    const double e = std::abs(estimate / truth - 1.0);
    errors.push_back(e);
    within += e <= tolerance;
    covered += ci[0] <= truth && truth <= ci[1];
    const double sd = std::log(ci[1] / estimate) / 1.959963984540054;
    z2 += std::pow(std::log(estimate / truth) / sd, 2.0);
  }
  void print(const char* what, double tolerance) const {
    std::vector<double> e = errors;
    std::sort(e.begin(), e.end());
    std::printf("  %-28s within +-%2.0f %%: %3d/%3d | |error| median %5.2f %%, 95th pct %5.2f %%, max %5.2f %% "
                "| 95 %% interval covers the truth: %3d/%3d = %5.1f %% | mean z^2 %.2f\n",
                what, 100.0 * tolerance, within, trials, 100.0 * e[e.size() / 2],
                100.0 * e[std::min(e.size() - 1, e.size() * 95 / 100)], 100.0 * e.back(), covered, trials,
                100.0 * covered / trials, z2 / trials);
  }
};

void monte_carlo(int seeds) {
  std::printf("Monte Carlo: %d seeds x 30 min at 200 Hz (3 axes per triad each)\n", seeds);
  Tally gyro_N, gyro_K, accel_N, accel_K;
  int warned = 0;
  const double start = cpu_s();
  for (int s = 1; s <= seeds; ++s) {
    const vic::StaticImuConfig c = vic::test::euroc_like_static_imu(1800.0, 1000 + static_cast<uint64_t>(s));
    const vic::NoiseIdentification r = vic::identify_imu_noise(vic::simulate_static_imu(c), "sim");
    warned += !r.warnings.empty();
    for (const std::string& w : r.warnings) std::printf("  seed %d warning: %s\n", 1000 + s, w.c_str());
    for (int i = 0; i < 3; ++i) {
      const NoiseAxisEstimate& g = r.gyro.axes[i];
      const NoiseAxisEstimate& a = r.accel.axes[i];
      gyro_N.add(g.noise_density, c.gyro.noise_density[i], g.noise_density_ci95, 0.10);
      gyro_K.add(g.random_walk, c.gyro.random_walk[i], g.random_walk_ci95, 0.30);
      accel_N.add(a.noise_density, c.accel.noise_density[i], a.noise_density_ci95, 0.10);
      accel_K.add(a.random_walk, c.accel.random_walk[i], a.random_walk_ci95, 0.30);
    }
  }
  gyro_N.print("gyroscope_noise_density", 0.10);
  gyro_K.print("gyroscope_random_walk", 0.30);
  accel_N.print("accelerometer_noise_density", 0.10);
  accel_K.print("accelerometer_random_walk", 0.30);
  std::printf("  recordings with a warning: %d/%d; CPU %.1f s (simulation included)\n", warned, seeds,
              cpu_s() - start);
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  std::printf("bench_noise\n");
  speed(runs);
  monte_carlo(seeds);
  return 0;
}
