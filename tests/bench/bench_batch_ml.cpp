// Benchmark of the batch-ml backend: prints the figures of its acceptance (issue 3).
//
//   bench_batch_ml [speed] [euroc] [extensions] [windows] [montecarlo [SEEDS]] [bad]   (no argument: all, 100 seeds)
//
//  speed       the full EuRoC imu_april cam0 dataset with scale-misalignment-gsens: wall and CPU
//              time of loading and of each stage, peak memory; the two sparse solvers compared;
//              the runtime of a 60 s simulated dataset against a 15 s one.
//  euroc       Nikolic 2016 Table III on EuRoC: calibrated ("intr. off") and
//              scale-misalignment-gsens ("intr. on"), the whole sequence and the windows 1-24 s,
//              24-47 s, 47-70 s, against EuRoC's published cam0 extrinsics and basalt's.
//  extensions  the same with the camera intrinsics and / or the line delay free, and the score
//              tests and cost parts of the two base fits.
//  windows     where the three EuRoC windows' disagreement comes from: per pair of windows the
//              extrinsic difference in units of the combined sigma, per window the time shift, the
//              motion excitation and the iterations, for the base fits and one suspect changed at a
//              time (start point, intrinsics of all frames, corner offset, bias walk, IMU noise,
//              outlier handling, time shift, one IMU-intrinsic group).
//  montecarlo  simulated MPU9150-grade data (Nikolic 2016 Table II noise, 400 Hz IMU, 20 Hz camera,
//              20 s, Table V-sized scale/misalignment, small g-sensitivity, 3 ms shift): RMS error,
//              mean error / sigma and std / reported sigma over the seeds.
//  bad         target never seen, IMU not covering the frames, no rotation, a 1 h IMU gap.
#include <sys/resource.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <ctime>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "common/error.hpp"
#include "estimate/calibrate.hpp"
#include "euroc_reference.hpp"
#include "io/euroc.hpp"
#include "math/so3.hpp"
#include "mpu9150_setup.hpp"
#include "sim/simulator.hpp"

using namespace vic;

namespace {

using vic::test::Clock;
using vic::test::cpu_now;
using vic::test::wall_since;
double peak_rss_mb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// The EuRoC sequence and its references (tests/common/euroc_reference.hpp).
using vic::test::euroc_dir;
using vic::test::basalt_R_imu_cam;
using vic::test::euroc_T_imu_cam;
const Eigen::Vector3d kBasaltP = vic::test::basalt_p_imu_cam();

Eigen::Vector3d p_imu_cam(const CalibrationResult& r) {
  const Eigen::Matrix4d& T = r.cameras[0].T_cam_imu;
  return -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
}
Eigen::Matrix3d R_imu_cam(const CalibrationResult& r) { return r.cameras[0].T_cam_imu.topLeftCorner<3, 3>().transpose(); }

// Frames and IMU samples of [t0, t1] s after the first frame (IMU with 0.5 s on either side).
Dataset window(const Dataset& d, double t0, double t1) {
  Dataset w = d;
  const int64_t origin = d.cameras[0].frames.front().t_ns;
  auto in = [&](int64_t t, double margin) {
    const double s = 1e-9 * static_cast<double>(t - origin);
    return s >= t0 - margin && s <= t1 + margin;
  };
  w.imu.clear();
  for (const ImuSample& s : d.imu) {
    if (in(s.t_ns, 0.5)) w.imu.push_back(s);
  }
  w.cameras[0].frames.clear();
  for (const Frame& f : d.cameras[0].frames) {
    if (in(f.t_ns, 0.0)) w.cameras[0].frames.push_back(f);
  }
  return w;
}

void print_timing(const char* label, const CalibrationResult& r, double wall, double cpu) {
  const CalibrationTiming& t = r.timing;
  std::printf("  %-18s wall %.3f s, cpu %.3f s: initialisation %.3f, integration+Jacobians %.3f, "
              "linearisation %.3f, solve %.3f, covariance %.3f (%d iterations)\n",
              label, wall, cpu, t.initialisation_s, t.integration_s, t.linearisation_s, t.solve_s, t.covariance_s,
              r.iterations);
}

// ------------------------------------------------------------------------------------------------

using vic::test::mpu9150_config;  // tests/common/mpu9150_setup.hpp

void bench_speed() {
  std::printf("== speed: EuRoC imu_april cam0 (72 s), scale-misalignment-gsens, one thread ==\n");
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    char line[128] = "";
    if (std::fgets(line, sizeof line, f)) std::printf(" machine load (/proc/loadavg): %s", line);
    std::fclose(f);
  }
  // Best of three runs (the machine is shared); loading included.
  double best_total = 1e9;
  for (int run = 0; run < 3; ++run) {
    const Clock::time_point w0 = Clock::now();
    const double c0 = cpu_now();
    const Dataset d = load_dataset(euroc_dir());
    const double load_wall = wall_since(w0), load_cpu = cpu_now() - c0;
    CalibrationOptions o;
    o.imu_model = VIC_IMU_SCALE_MISALIGNMENT_GSENS;
    const Clock::time_point w1 = Clock::now();
    const double c1 = cpu_now();
    const CalibrationResult r = calibrate(d, VIC_BACKEND_BATCH_ML, o);
    const double cal_wall = wall_since(w1), cal_cpu = cpu_now() - c1;
    std::printf(" run %d: total wall %.3f s (cpu %.3f s); loading wall %.3f s (cpu %.3f s), %zu IMU samples, %zu frames\n",
                run + 1, load_wall + cal_wall, load_cpu + cal_cpu, load_wall, load_cpu, d.imu.size(),
                d.cameras[0].frames.size());
    print_timing("calibrate", r, cal_wall, cal_cpu);
    best_total = std::min(best_total, load_wall + cal_wall);
  }
  std::printf(" best total wall %.3f s (goal <= 1 s); peak memory (RSS) %.1f MB\n", best_total, peak_rss_mb());

  std::printf(" sparse solvers on the same problem (solve = all iterations, covariance = final Schur):\n");
  const Dataset d = load_dataset(euroc_dir());
  for (BatchSolverMethod m : {BatchSolverMethod::kBlockElimination, BatchSolverMethod::kCholmod}) {
    CalibrationOptions o;
    o.imu_model = VIC_IMU_SCALE_MISALIGNMENT_GSENS;
    o.batch_solver = m;
    const CalibrationResult r = calibrate(d, VIC_BACKEND_BATCH_ML, o);
    const Eigen::Vector3d p = p_imu_cam(r);
    std::printf("  %-18s solve %.3f s, covariance %.3f s; p_imu_cam (%.6f, %.6f, %.6f) mm, sigma_x %.6f mm\n",
                m == BatchSolverMethod::kCholmod ? "CHOLMOD" : "block elimination", r.timing.solve_s,
                r.timing.covariance_s, 1e3 * p.x(), 1e3 * p.y(), 1e3 * p.z(),
                1e3 * r.cameras[0].sigma_translation_m.x());
  }

  std::printf(" scaling with the dataset's length (simulated, scale-misalignment-gsens, best of 5 runs):\n");
  double wall[2] = {0.0, 0.0}, cpu[2] = {0.0, 0.0};
  const double durations[2] = {15.0, 60.0};
  for (int i = 0; i < 2; ++i) {
    const SimOutput sim = simulate(mpu9150_config(1, durations[i]));
    CalibrationOptions o;
    o.imu_model = VIC_IMU_SCALE_MISALIGNMENT_GSENS;
    double best_wall = 1e9, best_cpu = 1e9;
    CalibrationResult r;
    for (int run = 0; run < 5; ++run) {
      const Clock::time_point w = Clock::now();
      const double c = cpu_now();
      r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
      best_cpu = std::min(best_cpu, cpu_now() - c);
      best_wall = std::min(best_wall, wall_since(w));
    }
    wall[i] = best_wall;
    cpu[i] = best_cpu;
    char label[32];
    std::snprintf(label, sizeof label, "%.0f s, last run", durations[i]);
    std::printf("  %4.0f s (%d frames): best wall %.3f s, best cpu %.3f s\n", durations[i], r.frames_used, best_wall, best_cpu);
    print_timing(label, r, r.runtime_s, best_cpu);
  }
  std::printf("  ratio 60 s / 15 s: wall %.2f, cpu %.2f (goal <= 4.5)\n\n", wall[1] / wall[0], cpu[1] / cpu[0]);
}

// ------------------------------------------------------------------------------------------------

struct EurocVariant {
  vic_imu_model model;
  unsigned extra_groups;
  const char* label;
  bool huber = false;            // Huber loss at 3 sigma, camera-only pre-filter kept
  double imu_noise_scale = 1.0;  // CalibrationOptions::imu_noise_scale
};

void bench_euroc(bool extensions) {
  std::printf("== EuRoC imu_april cam0 (Nikolic 2016 Table III analogue) ==\n");
  const Dataset full = load_dataset(euroc_dir());
  const Eigen::Matrix4d T_ref = euroc_T_imu_cam();
  const Eigen::Vector3d p_euroc = T_ref.topRightCorner<3, 1>();
  const Eigen::Matrix3d R_euroc = T_ref.topLeftCorner<3, 3>();
  std::printf(" references: EuRoC p_imu_cam (%.2f, %.2f, %.2f) mm; basalt (%.2f, %.2f, %.2f) mm; rotation "
              "EuRoC vs basalt %.2f mrad\n",
              1e3 * p_euroc.x(), 1e3 * p_euroc.y(), 1e3 * p_euroc.z(), 1e3 * kBasaltP.x(), 1e3 * kBasaltP.y(),
              1e3 * kBasaltP.z(), 1e3 * Log(R_euroc.transpose() * basalt_R_imu_cam()).norm());
  if (extensions) {
    // What the base fits' score tests say about the groups they hold fixed.
    for (vic_imu_model model : {VIC_IMU_CALIBRATED, VIC_IMU_SCALE_MISALIGNMENT_GSENS}) {
      CalibrationOptions o;
      o.imu_model = model;
      o.score_tests = true;
      const CalibrationResult r = calibrate(full, VIC_BACKEND_BATCH_ML, o);
      o.score_tests = false;
      const CalibrationResult plain = calibrate(full, VIC_BACKEND_BATCH_ML, o);
      std::printf(" %s fit: runtime %.3f s with the score tests, %.3f s without (cpu time of the process: see speed)\n",
                  imu_model_name(model), r.runtime_s, plain.runtime_s);
      std::printf(" score tests of the %s fit (all frames; statistic / dof):", imu_model_name(model));
      for (const ScoreTest& t : r.score_tests) std::printf(" %s %.1f/%d", t.name.c_str(), t.statistic, t.dof);
      std::printf("\n");
      std::printf("  cost parts per row: visual %.3f, gyro white %.3f, accel white %.3f, gyro walk %.3f, accel walk %.3f\n",
                  r.cost_parts.visual / r.cost_parts.visual_rows, r.cost_parts.gyro_white / r.cost_parts.gyro_white_rows,
                  r.cost_parts.accel_white / r.cost_parts.accel_white_rows,
                  r.cost_parts.gyro_bias_walk / r.cost_parts.gyro_bias_walk_rows,
                  r.cost_parts.accel_bias_walk / r.cost_parts.accel_bias_walk_rows);
    }
  }
  std::printf(" %-34s %-10s %-26s %-20s %9s %9s %9s %9s %9s %8s %8s %6s\n", "model", "window", "p_imu_cam [mm]",
              "sigma [mm]", "d_EuRoC", "d_basalt", "rot_EuRoC", "rot_bas.", "sig_rot", "ts [ms]", "ld[us]", "cost");
  std::printf(" %-34s %-10s %-26s %-20s %9s %9s %9s %9s %9s %8s %8s %6s\n", "", "", "", "", "[mm]", "[mm]", "[mrad]",
              "[mrad]", "[mrad]", "", "", "");
  const unsigned kIntr = param_group_bit(ParamGroup::kCameraIntrinsics);
  const unsigned kLd = param_group_bit(ParamGroup::kLineDelay);
  const unsigned kGyroSm = param_group_bit(ParamGroup::kGyroScale) | param_group_bit(ParamGroup::kGyroMisalignment);
  std::vector<EurocVariant> variants = {{VIC_IMU_CALIBRATED, 0, "calibrated"},
                                        {VIC_IMU_SCALE_MISALIGNMENT_GSENS, 0, "scale-misalignment-gsens"}};
  if (extensions) {
    variants = {{VIC_IMU_CALIBRATED, 0, "calibrated"},
                {VIC_IMU_CALIBRATED, kIntr, "calibrated +intrinsics"},
                {VIC_IMU_CALIBRATED, kLd, "calibrated +line_delay"},
                {VIC_IMU_CALIBRATED, kIntr | kLd, "calibrated +intrinsics +line_delay"},
                {VIC_IMU_SCALE_MISALIGNMENT_GSENS, 0, "sm-gsens"},
                {VIC_IMU_SCALE_MISALIGNMENT_GSENS, kIntr, "sm-gsens +intrinsics"},
                {VIC_IMU_SCALE_MISALIGNMENT_GSENS, kLd, "sm-gsens +line_delay"},
                {VIC_IMU_SCALE_MISALIGNMENT_GSENS, kIntr | kLd, "sm-gsens +intrinsics +line_delay"},
                {VIC_IMU_CALIBRATED, kGyroSm, "calibrated +gyro_scale +gyro_mis."},
                {VIC_IMU_CALIBRATED, kGyroSm | kIntr, "calibrated +gyro S_g +intrinsics"},
                {VIC_IMU_SCALE_MISALIGNMENT, 0, "scale-misalignment"},
                {VIC_IMU_CALIBRATED, 0, "calibrated huber", true},
                {VIC_IMU_SCALE_MISALIGNMENT_GSENS, 0, "sm-gsens huber", true},
                {VIC_IMU_CALIBRATED, 0, "calibrated imu noise x2", false, 2.0},
                {VIC_IMU_SCALE_MISALIGNMENT_GSENS, 0, "sm-gsens imu noise x2", false, 2.0}};
  }
  for (const EurocVariant& v : variants) {
    std::vector<Eigen::Vector3d> p_windows;
    std::vector<Eigen::Matrix3d> R_windows;
    const double windows[4][2] = {{0.0, 1e9}, {1.0, 24.0}, {24.0, 47.0}, {47.0, 70.0}};
    for (int w = 0; w < 4; ++w) {
      const Dataset d = w == 0 ? full : window(full, windows[w][0], windows[w][1]);
      CalibrationOptions o;
      o.imu_model = v.model;
      o.extra_groups = v.extra_groups;
      o.imu_noise_scale = v.imu_noise_scale;
      if (v.huber) o.robust_loss = CalibrationOptions::RobustLoss::kHuber;
      char label[32];
      if (w == 0) {
        std::snprintf(label, sizeof label, "all");
      } else {
        std::snprintf(label, sizeof label, "%.0f-%.0f s", windows[w][0], windows[w][1]);
      }
      try {
        const CalibrationResult r = calibrate(d, VIC_BACKEND_BATCH_ML, o);
        const Eigen::Vector3d p = p_imu_cam(r);
        const Eigen::Matrix3d R = R_imu_cam(r);
        const Eigen::Vector3d s = 1e3 * r.cameras[0].sigma_translation_m;
        std::printf(" %-34s %-10s (%7.2f, %7.2f, %6.2f) (%5.2f, %5.2f, %5.2f) %9.2f %9.2f %9.2f %9.2f %9.3f %8.3f %8.2f %6.3f\n",
                    v.label, label, 1e3 * p.x(), 1e3 * p.y(), 1e3 * p.z(), s.x(), s.y(), s.z(),
                    1e3 * (p - p_euroc).norm(), 1e3 * (p - kBasaltP).norm(), 1e3 * Log(R_euroc.transpose() * R).norm(),
                    1e3 * Log(basalt_R_imu_cam().transpose() * R).norm(), 1e3 * r.cameras[0].sigma_rotation_rad.norm(),
                    1e3 * r.cameras[0].timeshift_cam_imu, 1e6 * r.cameras[0].line_delay.value_or(0.0), r.normalized_cost);
        if (v.extra_groups & kIntr) {
          const Eigen::VectorXd& c = r.cameras[0].camera->params();
          std::printf("   intrinsics: f (%.2f, %.2f) c (%.2f, %.2f) k (%.4f, %.4f, %.5f, %.5f); camchain f (%.2f, %.2f) c (%.2f, %.2f)\n",
                      c(0), c(1), c(2), c(3), c(4), c(5), c(6), c(7), full.cameras[0].model->params()(0),
                      full.cameras[0].model->params()(1), full.cameras[0].model->params()(2),
                      full.cameras[0].model->params()(3));
        }
        if (w > 0) {
          p_windows.push_back(p);
          R_windows.push_back(R);
        }
      } catch (const Error& e) {
        std::printf(" %-34s %-10s failed: %s\n", v.label, label, e.what());
      }
    }
    double dp = 0.0, dr = 0.0;
    for (size_t i = 0; i < p_windows.size(); ++i) {
      for (size_t j = i + 1; j < p_windows.size(); ++j) {
        dp = std::max(dp, (p_windows[i] - p_windows[j]).norm());
        dr = std::max(dr, Log(R_windows[i].transpose() * R_windows[j]).norm());
      }
    }
    std::printf(" %-34s windows agree within %.2f mm and %.2f mrad (goal 2 mm, 2 mrad)\n", v.label, 1e3 * dp, 1e3 * dr);
  }
  std::printf("\n");
}

// ------------------------------------------------------------------------------------------------

// Where the three EuRoC windows' disagreement comes from: per pair of windows the extrinsic
// difference against the windows' combined covariance (the windows share no frames, so their
// estimates are independent and cov(a - b) = cov_a + cov_b), for the base fits and for variants that
// each change one suspect (camera intrinsics, bias walk, IMU noise, corner convention, outliers),
// plus each window's motion excitation.
struct WindowFit {
  Eigen::Vector3d p, rot_vs_first;  // p_imu_cam; Log(R_C_B,first^T R_C_B) (IMU frame)
  Eigen::Matrix3d R_C_B;
  Eigen::Matrix<double, 6, 6> cov;
  double timeshift = 0.0, cost = 0.0;
  int iterations = 0;
  bool converged = false;
  Eigen::Vector3d S_g_diag, sigma_S_g_diag;  // gyro scale and its sigma (0: not estimated)
};

void print_window_agreement(const char* label, const std::vector<WindowFit>& w) {
  double dp = 0.0, dr = 0.0, z_max = 0.0, chi2_max = 0.0;
  std::string pairs;
  for (size_t i = 0; i < w.size(); ++i) {
    for (size_t j = i + 1; j < w.size(); ++j) {
      Eigen::Matrix<double, 6, 1> d;
      d.head<3>() = Log(w[i].R_C_B.transpose() * w[j].R_C_B);  // same IMU-frame convention as cov
      d.tail<3>() = w[j].p - w[i].p;
      const Eigen::Matrix<double, 6, 6> C = w[i].cov + w[j].cov;
      const double chi2 = d.dot(C.ldlt().solve(d));
      dp = std::max(dp, d.tail<3>().norm());
      dr = std::max(dr, d.head<3>().norm());
      chi2_max = std::max(chi2_max, chi2);
      char buf[256];
      std::snprintf(buf, sizeof buf, "\n    %zu-%zu: dp (%6.2f, %6.2f, %6.2f) mm = (%5.1f, %5.1f, %5.1f) sigma; drot (%5.2f, %5.2f, %5.2f) mrad = (%5.1f, %5.1f, %5.1f) sigma; chi2(6) %.0f",
                    i + 1, j + 1, 1e3 * d(3), 1e3 * d(4), 1e3 * d(5), d(3) / std::sqrt(C(3, 3)), d(4) / std::sqrt(C(4, 4)),
                    d(5) / std::sqrt(C(5, 5)), 1e3 * d(0), 1e3 * d(1), 1e3 * d(2), d(0) / std::sqrt(C(0, 0)),
                    d(1) / std::sqrt(C(1, 1)), d(2) / std::sqrt(C(2, 2)), chi2);
      pairs += buf;
      for (int k = 0; k < 6; ++k) z_max = std::max(z_max, std::abs(d(k)) / std::sqrt(C(k, k)));
    }
  }
  std::printf("  %-40s max |dp| %6.2f mm, max |drot| %5.2f mrad, max |z| %5.1f, max chi2(6) %6.0f; ts [ms]", label,
              1e3 * dp, 1e3 * dr, z_max, chi2_max);
  for (const WindowFit& f : w) std::printf(" %.3f", 1e3 * f.timeshift);
  std::printf("; iterations");
  for (const WindowFit& f : w) std::printf(" %d%s", f.iterations, f.converged ? "" : " (NOT converged)");
  std::printf("; p_imu_cam [mm]");
  for (const WindowFit& f : w) std::printf(" (%.2f %.2f %.2f)", 1e3 * f.p.x(), 1e3 * f.p.y(), 1e3 * f.p.z());
  std::printf("; sigma_p [mm]");
  for (const WindowFit& f : w) {
    std::printf(" (%.2f %.2f %.2f)", 1e3 * std::sqrt(f.cov(3, 3)), 1e3 * std::sqrt(f.cov(4, 4)), 1e3 * std::sqrt(f.cov(5, 5)));
  }
  if (w[0].sigma_S_g_diag.maxCoeff() > 0.0) {
    std::printf("\n    gyro scale diag(S_g) per window (sigma):");
    for (const WindowFit& f : w) {
      std::printf(" (%.4f %.4f %.4f) (%.4f %.4f %.4f)", f.S_g_diag.x(), f.S_g_diag.y(), f.S_g_diag.z(),
                  f.sigma_S_g_diag.x(), f.sigma_S_g_diag.y(), f.sigma_S_g_diag.z());
    }
  }
  std::printf("%s\n", pairs.c_str());
}

void bench_windows() {
  std::printf("== EuRoC windows 1-24 s, 24-47 s, 47-70 s: sources of the disagreement ==\n");
  const Dataset full = load_dataset(euroc_dir());
  const double windows[3][2] = {{1.0, 24.0}, {24.0, 47.0}, {47.0, 70.0}};
  // Motion excitation per window: RMS angular rate and RMS specific force minus its mean, per IMU axis.
  for (const auto& win : windows) {
    const Dataset d = window(full, win[0], win[1]);
    Eigen::Vector3d w2 = Eigen::Vector3d::Zero(), a_mean = Eigen::Vector3d::Zero(), a2 = Eigen::Vector3d::Zero();
    for (const ImuSample& s : d.imu) {
      w2 += s.gyro.cwiseAbs2();
      a_mean += s.accel;
    }
    a_mean /= static_cast<double>(d.imu.size());
    for (const ImuSample& s : d.imu) a2 += (s.accel - a_mean).cwiseAbs2();
    const double n = static_cast<double>(d.imu.size());
    size_t corners = 0;
    for (const Frame& f : d.cameras[0].frames) corners += f.observations.size();
    std::printf(" %2.0f-%2.0f s: %zu frames, %zu corners; RMS rate (%.2f, %.2f, %.2f) rad/s; RMS accel - mean (%.2f, %.2f, %.2f) m/s^2\n",
                win[0], win[1], d.cameras[0].frames.size(), corners, std::sqrt(w2.x() / n), std::sqrt(w2.y() / n),
                std::sqrt(w2.z() / n), std::sqrt(a2.x() / n), std::sqrt(a2.y() / n), std::sqrt(a2.z() / n));
  }
  struct Variant {
    const char* label;
    std::function<void(Dataset*, CalibrationOptions*)> change;
  };
  const std::vector<Variant> variants = {
      {"base", [](Dataset*, CalibrationOptions*) {}},
      {"corners + (0.5, 0.5) px", [](Dataset* d, CalibrationOptions*) {
         for (Frame& f : d->cameras[0].frames) for (Observation& o : f.observations) o.uv += Eigen::Vector2d(0.5, 0.5);
       }},
      {"bias walk x0.1", [](Dataset*, CalibrationOptions* o) { o->bias_walk_scale = 0.1; }},
      {"bias walk x10", [](Dataset*, CalibrationOptions* o) { o->bias_walk_scale = 10.0; }},
      {"imu noise x2", [](Dataset*, CalibrationOptions* o) { o->imu_noise_scale = 2.0; }},
      {"outliers at 3 sigma + Huber", [](Dataset*, CalibrationOptions* o) {
         o->outlier_rejection_sigmas = 3.0;
         o->robust_loss = CalibrationOptions::RobustLoss::kHuber;
       }},
      {"no outlier rejection", [](Dataset*, CalibrationOptions* o) { o->outlier_rejection_sigmas = 0.0; }},
      {"time shift fixed at 0", [](Dataset*, CalibrationOptions* o) { o->estimate_timeshift = false; }},
  };
  for (vic_imu_model model : {VIC_IMU_CALIBRATED, VIC_IMU_SCALE_MISALIGNMENT, VIC_IMU_SCALE_MISALIGNMENT_GSENS}) {
    std::printf(" %s:\n", imu_model_name(model));
    // The fit on all frames, and with the intrinsics free (then held fixed in each window).
    CalibrationOptions oa;
    oa.imu_model = model;
    const CalibrationResult all = calibrate(full, VIC_BACKEND_BATCH_ML, oa);
    oa.extra_groups = param_group_bit(ParamGroup::kCameraIntrinsics);
    const CalibrationResult all_intr = calibrate(full, VIC_BACKEND_BATCH_ML, oa);
    const Eigen::VectorXd& ci = all_intr.cameras[0].camera->params();
    const Eigen::VectorXd& si = all_intr.cameras[0].sigma_camera_params;
    std::printf("  intrinsics from all frames: f (%.3f, %.3f) c (%.3f, %.3f) k (%.5f, %.5f, %.6f, %.6f); sigma f (%.3f, %.3f) "
                "c (%.3f, %.3f); camchain f (%.3f, %.3f) c (%.3f, %.3f) k (%.5f, %.5f, %.6f, %.6f)\n",
                ci(0), ci(1), ci(2), ci(3), ci(4), ci(5), ci(6), ci(7), si(0), si(1), si(2), si(3),
                full.cameras[0].model->params()(0), full.cameras[0].model->params()(1), full.cameras[0].model->params()(2),
                full.cameras[0].model->params()(3), full.cameras[0].model->params()(4), full.cameras[0].model->params()(5),
                full.cameras[0].model->params()(6), full.cameras[0].model->params()(7));
    std::vector<Variant> per_model = variants;
    per_model.insert(per_model.begin() + 1, Variant{"start at the all-frames estimate", [&](Dataset*, CalibrationOptions* o) {
                                                    o->initial_T_cam_imu = all.cameras[0].T_cam_imu;
                                                    o->initial_timeshift = all.cameras[0].timeshift_cam_imu;
                                                    o->initial_imu = all.imu;
                                                  }});
    per_model.insert(per_model.begin() + 2, Variant{"intrinsics of all frames, fixed", [&](Dataset* d, CalibrationOptions*) {
                                                    d->cameras[0].model = all_intr.cameras[0].camera;
                                                  }});
    if (model == VIC_IMU_CALIBRATED) {
      // One IMU-intrinsic group at a time on top of the all-frames intrinsics: which one moves the
      // weakly excited first window.
      const std::pair<const char*, ParamGroup> groups[] = {{"intr. fixed + gyro scale", ParamGroup::kGyroScale},
                                                           {"intr. fixed + gyro misalignment", ParamGroup::kGyroMisalignment},
                                                           {"intr. fixed + g-sensitivity", ParamGroup::kGyroGSensitivity},
                                                           {"intr. fixed + accel scale", ParamGroup::kAccelScale},
                                                           {"intr. fixed + accel misalignment", ParamGroup::kAccelMisalignment}};
      for (const auto& [label, group] : groups) {
        per_model.push_back(Variant{label, [&, group = group](Dataset* d, CalibrationOptions* o) {
                                      d->cameras[0].model = all_intr.cameras[0].camera;
                                      o->extra_groups = param_group_bit(group);
                                    }});
      }
    }
    for (const Variant& v : per_model) {
      std::vector<WindowFit> fits;
      try {
        for (const auto& win : windows) {
          Dataset d = window(full, win[0], win[1]);
          CalibrationOptions o;
          o.imu_model = model;
          v.change(&d, &o);
          const CalibrationResult r = calibrate(d, VIC_BACKEND_BATCH_ML, o);
          WindowFit f;
          f.p = p_imu_cam(r);
          f.R_C_B = r.cameras[0].T_cam_imu.topLeftCorner<3, 3>();
          f.cov = r.cameras[0].cov_extrinsic;
          f.timeshift = r.cameras[0].timeshift_cam_imu;
          f.cost = r.normalized_cost;
          f.iterations = r.iterations;
          f.converged = r.converged;
          f.S_g_diag = r.imu.S_g.diagonal();
          f.sigma_S_g_diag = r.sigma_S_g.diagonal();
          fits.push_back(f);
        }
        print_window_agreement(v.label, fits);
      } catch (const Error& e) {
        std::printf("  %-40s failed: %s\n", v.label, e.what());
      }
    }
  }
  std::printf("\n");
}

// ------------------------------------------------------------------------------------------------

void bench_montecarlo(int seeds) {
  std::printf("== Monte Carlo: %d seeds, MPU9150-grade simulation, scale-misalignment-gsens ==\n", seeds);
  std::vector<Eigen::Matrix<double, 7, 1>> errors, sigmas;
  double max_iterations = 0, sum_cost = 0.0, sum_runtime = 0.0;
  int failures = 0;
  for (int s = 0; s < seeds; ++s) {
    std::fprintf(stderr, "\rmontecarlo: seed %d/%d", s + 1, seeds);  // progress (stdout keeps the figures)
    if (s + 1 == seeds) std::fputc('\n', stderr);
    const SimOutput sim = simulate(mpu9150_config(1000 + s, 20.0));
    CalibrationOptions o;
    o.imu_model = VIC_IMU_SCALE_MISALIGNMENT_GSENS;
    try {
      const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
      const Eigen::Matrix4d& T = r.cameras[0].T_cam_imu;
      const Eigen::Matrix4d& Tt = sim.truth.cameras[0].T_cam_imu;
      Eigen::Matrix<double, 7, 1> e, sg;
      e.head<3>() = Log(Tt.topLeftCorner<3, 3>().transpose() * T.topLeftCorner<3, 3>());
      e.segment<3>(3) = p_imu_cam(r) + Tt.topLeftCorner<3, 3>().transpose() * Tt.topRightCorner<3, 1>();
      e(6) = r.cameras[0].timeshift_cam_imu - sim.truth.cameras[0].timeshift_cam_imu;
      sg << r.cameras[0].sigma_rotation_rad, r.cameras[0].sigma_translation_m, r.cameras[0].sigma_timeshift_s;
      errors.push_back(e);
      sigmas.push_back(sg);
      max_iterations = std::max<double>(max_iterations, r.iterations);
      sum_cost += r.normalized_cost;
      sum_runtime += r.runtime_s;
    } catch (const Error& e) {
      ++failures;
      std::printf(" seed %d failed: %s\n", 1000 + s, e.what());
    }
  }
  const int n = static_cast<int>(errors.size());
  Eigen::Matrix<double, 7, 1> mean = Eigen::Matrix<double, 7, 1>::Zero(), ms = mean, msig2 = mean, var = mean;
  for (int i = 0; i < n; ++i) {
    mean += errors[i] / n;
    ms += errors[i].cwiseAbs2() / n;
    msig2 += sigmas[i].cwiseAbs2() / n;
  }
  for (int i = 0; i < n; ++i) var += (errors[i] - mean).cwiseAbs2() / (n - 1);
  const char* names[7] = {"rotation x", "rotation y", "rotation z", "translation x", "translation y", "translation z",
                          "time shift"};
  const double unit[7] = {1e3, 1e3, 1e3, 1e3, 1e3, 1e3, 1e6};
  const char* units[7] = {"mrad", "mrad", "mrad", "mm", "mm", "mm", "us"};
  const double goal[7] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 20.0};
  std::printf(" %d runs (%d failed), normalised cost mean %.4f, iterations <= %.0f, mean runtime %.3f s\n", n,
              failures, sum_cost / n, max_iterations, sum_runtime / n);
  std::printf(" %-14s %10s %6s %10s %10s %12s %12s\n", "", "RMS error", "goal", "mean err", "sigma", "mean/sigma",
              "std/sigma");
  bool all = failures == 0;
  for (int i = 0; i < 7; ++i) {
    const double sigma = std::sqrt(msig2(i));
    const double rms = std::sqrt(ms(i));
    const double z = mean(i) / sigma, spread = std::sqrt(var(i)) / sigma;
    const bool ok = unit[i] * rms <= goal[i] && std::abs(z) < 0.3 && spread > 0.8 && spread < 1.2;
    all = all && ok;
    std::printf(" %-14s %7.4f %-4s %4.0f %10.4f %10.4f %12.3f %12.3f %s\n", names[i], unit[i] * rms, units[i], goal[i],
                unit[i] * mean(i), unit[i] * sigma, z, spread, ok ? "" : "  <- outside the goal");
  }
  std::printf(" goals: RMS <= 1 mm, 1 mrad, 20 us; |mean| < 0.3 sigma; std within +-20 %% of sigma "
              "(1-sigma sampling error of std/sigma with %d seeds: %.3f): %s\n\n",
              n, 1.0 / std::sqrt(2.0 * (n - 1)), all ? "all met" : "NOT all met");
}

// ------------------------------------------------------------------------------------------------

void bench_bad() {
  std::printf("== bad data (exit 1: not observable / diverged, exit 2: bad input) ==\n");
  const SimOutput sim = simulate(mpu9150_config(1, 10.0));
  auto report = [](const char* label, const Dataset& d) {
    try {
      calibrate(d, VIC_BACKEND_BATCH_ML, CalibrationOptions());
      std::printf(" %-26s no error (unexpected)\n", label);
    } catch (const Error& e) {
      const int exit_code = e.status() == VIC_ERROR_BAD_INPUT ? 2 : 1;
      std::printf(" %-26s exit %d (status %d): %s\n", label, exit_code, static_cast<int>(e.status()), e.what());
    }
  };
  Dataset d = sim.dataset;
  d.cameras[0].frames.clear();
  report("target never seen", d);
  d = sim.dataset;
  for (ImuSample& s : d.imu) s.t_ns += 600 * 1000000000LL;
  report("IMU not covering frames", d);
  d = sim.dataset;
  d.imu.resize(d.imu.size() / 3);
  report("IMU covering a third", d);
  SimConfig c = mpu9150_config(2, 10.0);
  c.trajectory.rotation_amplitude_rad.setZero();
  report("no rotation", simulate(c).dataset);
  d = sim.dataset;
  for (size_t i = d.imu.size() / 2; i < d.imu.size(); ++i) d.imu[i].t_ns += 3600 * 1000000000LL;
  report("1 h gap in the IMU", d);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  bool speed = argc == 1, euroc = argc == 1, extensions = argc == 1, montecarlo = argc == 1, bad = argc == 1,
       windows = argc == 1;
  int seeds = 100;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "speed") speed = true;
    else if (a == "euroc") euroc = true;
    else if (a == "extensions") extensions = true;
    else if (a == "bad") bad = true;
    else if (a == "windows") windows = true;
    else if (a == "montecarlo") {
      montecarlo = true;
      if (i + 1 < argc && std::atoi(argv[i + 1]) > 0) seeds = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [speed] [euroc] [extensions] [windows] [montecarlo [SEEDS]] [bad]\n", argv[0]);
      return 2;
    }
  }
  try {
    if (speed) bench_speed();
    if (euroc && !extensions) bench_euroc(false);
    if (extensions) bench_euroc(true);
    if (windows) bench_windows();
    if (montecarlo) bench_montecarlo(seeds);
    if (bad) bench_bad();
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_batch_ml: %s\n", e.what());
    return 1;
  }
  return 0;
}
