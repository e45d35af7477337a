// vic diagnose: wall and CPU time of a whole diagnosis of a 20 s simulated dataset (acceptance:
// <= 30 s on one core), on clean data and on data hiding one and two effects or a bias walk 7x the
// stated one, with what it named, the bias_instability test, the held-out likelihood and step 2's
// statistics; and, when the shared EuRoC data is there, of the 72 s imu_april recording.
// Usage: bench_diagnose [RUNS (default 3)]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "diagnose/diagnose.hpp"
#include "io/euroc.hpp"
#include "sim/simulator.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string causes_of(const vic::Diagnosis& d) {
  std::string s;
  for (vic::Effect e : d.causes) s += (s.empty() ? "" : ",") + std::string(vic::effect_name(e));
  return s.empty() ? "none" : s;
}

void bench(const char* name, const vic::Dataset& dataset, int runs) {
  std::vector<double> wall, cpu;
  vic::Diagnosis d;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    d = vic::diagnose(dataset, vic::DiagnosisOptions());
    cpu.push_back(cpu_seconds() - c0);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  std::printf("%-34s frames %5zu  wall median %6.2f s (min %6.2f)  cpu median %6.2f s  steps %zu  causes %s\n", name,
              dataset.cameras[0].frames.size(), wall[wall.size() / 2], wall.front(), cpu[cpu.size() / 2],
              d.steps.size(), causes_of(d).c_str());
  for (const vic::EffectTest& t : d.effects) {
    if (t.effect != vic::Effect::kBiasInstability) continue;
    std::printf("  bias_instability: LR %.4g  p %.3g  walk scale %.3g +- %.3g\n", t.statistic, t.p_value, t.estimate(0),
                t.sigma.size() ? t.sigma(0) : 0.0);
  }
  std::printf("  held-out -2 ln L (Laplace): base %.1f  extended %.1f\n", d.gain.validation_neg2_log_likelihood_base,
              d.gain.validation_neg2_log_likelihood_extended);
  // Step 2: the base fit's residual statistics against the replicas simulated from it.
  const vic::SimulationComparison& c = d.simulation_comparison;
  std::printf("  simulation comparison (%d replicas): %s\n", c.replicas, c.consistent ? "consistent" : "differs");
  for (const vic::StatisticComparison& s : c.statistics) {
    std::printf("    %-20s measured %10.4g  simulated %10.4g +- %9.3g  z %8.2f  p_holm %8.2g%s\n", s.name.c_str(),
                s.measured, s.simulated_mean, s.simulated_sigma, s.z, s.p_adjusted, s.significant ? "  *" : "");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::printf("bench_diagnose: %d runs each (acceptance: a 20 s dataset in <= 30 s on one core)\n", runs);
  struct Case {
    const char* name;
    std::function<void(vic::SimConfig*)> hide;
    double walk_factor = 1.0;  // actual random walks = the stated (imu.yaml) x this
  };
  const std::vector<Case> cases = {
      {"20 s clean", [](vic::SimConfig*) {}},
      {"20 s timeshift 4 ms", [](vic::SimConfig* c) { c->timeshift_cam_imu = 0.004; }},
      {"20 s line delay 30 us + noise x3", [](vic::SimConfig* c) {
         c->line_delay = 30e-6;
         c->imu_noise_scale = 3.0;
       }},
      {"20 s bias walk x7", [](vic::SimConfig*) {}, 7.0}};
  for (const Case& c : cases) {
    vic::SimConfig config;
    c.hide(&config);
    config.imu_noise.gyroscope_random_walk *= c.walk_factor;
    config.imu_noise.accelerometer_random_walk *= c.walk_factor;
    vic::Dataset dataset = vic::simulate(config).dataset;
    dataset.imu_noise = vic::ImuNoise();  // imu.yaml states the default walk
    bench(c.name, dataset, runs);
  }
  const std::string euroc = std::string(VIC_SHARED_DATA_DIR) + "/euroc-imu-april-cam0";
  if (std::filesystem::is_directory(euroc)) {
    bench("EuRoC imu_april cam0 (72 s)", vic::load_dataset(euroc), 1);
  }
  return 0;
}
