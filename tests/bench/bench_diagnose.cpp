// vic diagnose: wall and CPU time of a whole diagnosis of a 20 s simulated dataset (acceptance:
// <= 30 s on one core), on clean data and on data hiding one and two effects or a bias walk 7x the
// stated one, with what it named, the bias_instability test, the held-out likelihood and step 2's
// statistics; and, when the shared EuRoC data is there, of the 72 s imu_april recording.
// `inject`: effects injected into the real EuRoC data (the IMU clock shifted by 3 ms; the gyro's y
// axis scaled by 1.01): what vic names, and the extended model fitted to the unmodified and the
// injected data, whose difference must be what was injected (issue 6, "On the real data").
// Usage: bench_diagnose [RUNS (default 3)] | bench_diagnose inject
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "diagnose/diagnose.hpp"
#include "diagnose/effects.hpp"
#include "estimate/calibrate.hpp"
#include "euroc_reference.hpp"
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

// One injection: what vic names on the injected data, then the injected data's extended model (with
// the injected effect in it) fitted to both recordings; `measure` prints the injected quantity.
void bench_injection(const char* name, const vic::Dataset& real, vic::Effect injected,
                     const std::function<void(vic::Dataset*)>& inject,
                     const std::function<void(const vic::CalibrationResult&, const char*)>& measure) {
  vic::Dataset modified = real;
  inject(&modified);
  const auto t0 = std::chrono::steady_clock::now();
  const vic::Diagnosis d = vic::diagnose(modified, vic::DiagnosisOptions());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: diagnose %.1f s, causes %s\n", name, wall, causes_of(d).c_str());
  for (const vic::EffectTest& t : d.effects) {
    if (t.effect != injected) continue;
    std::printf("  %s against the base model: statistic %.4g (dof %d), rank %d of %zu, one-step estimate",
                vic::effect_name(injected), t.statistic, t.dof,
                static_cast<int>(&t - d.effects.data()) + 1, d.effects.size());
    for (int i = 0; i < t.estimate.size(); ++i) std::printf(" %.6g", t.estimate(i));
    std::printf("\n");
  }
  vic::DiagnosisModel model = d.extended;
  if (!model.has(injected)) model.added.push_back(injected);
  const vic::CalibrationOptions o = vic::model_options(model, 0.0, nullptr);
  std::printf("  model %s fitted to both:\n", model.name().c_str());
  measure(vic::calibrate(real, VIC_BACKEND_BATCH_ML, o), "unmodified");
  measure(vic::calibrate(modified, VIC_BACKEND_BATCH_ML, o), "injected  ");
}

int bench_injections() {
  const std::string euroc = vic::test::euroc_dir();
  if (!std::filesystem::is_directory(euroc)) {
    std::printf("bench_diagnose inject: %s not found; skipped\n", euroc.c_str());
    return 0;
  }
  const vic::Dataset real = vic::load_dataset(euroc);
  bench_injection(
      "EuRoC, IMU clock + 3 ms (every IMU stamp + 3e6 ns)", real, vic::Effect::kTimeshift,
      [](vic::Dataset* d) {
        for (vic::ImuSample& s : d->imu) s.t_ns += 3000000;
      },
      [](const vic::CalibrationResult& r, const char* label) {
        std::printf("    %s timeshift_cam_imu %.4f +- %.4f ms\n", label, 1e3 * r.cameras[0].timeshift_cam_imu,
                    1e3 * r.cameras[0].sigma_timeshift_s);
      });
  bench_injection(
      "EuRoC, gyro y x 1.01", real, vic::Effect::kGyroScale,
      [](vic::Dataset* d) {
        for (vic::ImuSample& s : d->imu) s.gyro.y() *= 1.01;
      },
      [](const vic::CalibrationResult& r, const char* label) {
        std::printf("    %s S_g diagonal %.5f %.5f %.5f +- %.5f %.5f %.5f\n", label, r.imu.S_g(0, 0), r.imu.S_g(1, 1),
                    r.imu.S_g(2, 2), r.sigma_S_g(0, 0), r.sigma_S_g(1, 1), r.sigma_S_g(2, 2));
      });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "inject") return bench_injections();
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
  const std::string euroc = vic::test::euroc_dir();
  if (std::filesystem::is_directory(euroc)) {
    bench("EuRoC imu_april cam0 (72 s)", vic::load_dataset(euroc), 1);
  }
  return 0;
}
