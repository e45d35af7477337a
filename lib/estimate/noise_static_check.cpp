#include "estimate/noise_static_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.hpp"

namespace vic {
namespace {

constexpr double kMadToSigma = 1.4826;       // Gaussian: sigma = 1.4826 MAD
constexpr double kGapFactor = 1.5;           // an interval this many median intervals is a gap
constexpr double kMaxMissingFraction = 0.01;
constexpr double kMovedZ = 50.0;
constexpr double kDisturbedZ = 10.0;
constexpr double kPervasiveRatio = 10.0;
constexpr size_t kMinWindows = 20;
constexpr size_t kMaxScaleSamples = 100000;
constexpr double kMotionSize[2] = {0.01, 0.05};  // rad/s (gyro), m/s^2 (accel)

double median_of(std::vector<double>& v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// Robust scale of v: 1.4826 MAD, or the standard deviation when the MAD is 0 (heavily quantised
// values). Reorders v.
double robust_scale(std::vector<double>& v, double* median) {
  *median = median_of(v);
  std::vector<double> deviation(v.size());
  for (size_t i = 0; i < v.size(); ++i) deviation[i] = std::abs(v[i] - *median);
  double scale = kMadToSigma * median_of(deviation);
  if (scale > 0.0) return scale;
  double sum = 0.0;
  for (double x : v) sum += (x - *median) * (x - *median);
  return std::sqrt(sum / static_cast<double>(v.size()));
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b, c, d);
  return buffer;
}

struct Evidence {
  double z = 0.0;       // excursion size over the robust scale
  double size = 0.0;    // the excursion, channel units
  double t_s = 0.0;     // where, s after the first sample
  double window_s = 0.0;
  int channel = -1;
};

}  // namespace

const char* channel_name(int channel) {
  static const char* names[6] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
  return names[channel];
}

const char* channel_unit(int channel) { return channel < 3 ? "rad/s" : "m/s^2"; }

SamplingSummary summarize_sampling(const std::vector<ImuSample>& imu, const std::string& source) {
  const size_t n = imu.size();
  std::vector<int64_t> dt(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    dt[k] = imu[k + 1].t_ns - imu[k].t_ns;
    if (dt[k] <= 0) {
      throw_bad_input(source, 0,
                      "IMU sample " + std::to_string(k + 1) + " (t = " +
                          std::to_string(imu[k + 1].t_ns) +
                          " ns): timestamps must strictly increase");
    }
  }
  std::vector<int64_t> sorted(dt);
  const size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  const double median_dt = static_cast<double>(sorted[mid]);

  SamplingSummary summary;
  summary.duration_s = 1e-9 * static_cast<double>(imu.back().t_ns - imu.front().t_ns);
  double regular_sum = 0.0;
  size_t regular = 0;
  for (size_t k = 0; k < dt.size(); ++k) {
    const double d = static_cast<double>(dt[k]);
    if (d <= kGapFactor * median_dt) {
      regular_sum += d;
      ++regular;
      continue;
    }
    ++summary.gaps;
    summary.missing_samples += static_cast<size_t>(std::llround(d / median_dt)) - 1;
    if (1e-9 * d > summary.longest_gap_s) {
      summary.longest_gap_s = 1e-9 * d;
      summary.longest_gap_at_s = 1e-9 * static_cast<double>(imu[k].t_ns - imu.front().t_ns);
    }
  }
  summary.rate_hz = 1e9 * static_cast<double>(regular) / regular_sum;
  if (static_cast<double>(summary.missing_samples) >
      kMaxMissingFraction * static_cast<double>(n + summary.missing_samples)) {
    throw_bad_input(source, 0,
                    format("%.0f samples are missing in %.0f gaps (the longest %.3f s at t = %.3f "
                           "s after the start); the Allan variance needs uniform sampling",
                           static_cast<double>(summary.missing_samples),
                           static_cast<double>(summary.gaps), summary.longest_gap_s,
                           summary.longest_gap_at_s));
  }
  return summary;
}

MotionCheck check_static(const std::array<std::vector<double>, 6>& channels, double rate_hz) {
  const size_t n = channels[0].size();
  Evidence strongest;      // the largest excursion (in z) over both scales and all channels
  Evidence pervasive;      // the largest scatter ratio of the 1 s means
  double pervasive_ratio = 0.0;
  std::vector<double> means, diffs, work;
  for (double window_s : {1.0, 10.0}) {
    const size_t W = std::max<size_t>(1, static_cast<size_t>(std::llround(window_s * rate_hz)));
    const size_t J = n / W;
    if (J < kMinWindows) continue;
    for (int c = 0; c < 6; ++c) {
      const std::vector<double>& y = channels[c];
      means.assign(J, 0.0);
      for (size_t j = 0; j < J; ++j) {
        double sum = 0.0;
        for (size_t k = j * W; k < (j + 1) * W; ++k) sum += y[k];
        means[j] = sum / static_cast<double>(W);
      }
      diffs.resize(J - 1);
      for (size_t j = 0; j + 1 < J; ++j) diffs[j] = means[j + 1] - means[j];
      work = diffs;
      double median = 0.0;
      const double scale = robust_scale(work, &median);
      if (!(scale > 0.0)) continue;  // a constant channel is reported elsewhere
      for (size_t j = 0; j + 1 < J; ++j) {
        const double z = std::abs(diffs[j] - median) / scale;
        if (z > strongest.z) {
          strongest = {z, std::abs(diffs[j]), static_cast<double>((j + 1) * W) / rate_hz, window_s,
                       c};
        }
      }
      if (window_s != 1.0 || W < 2) continue;
      // The first differences' robust scale from at most ~100000 of them, evenly spread.
      const size_t stride = std::max<size_t>(1, (n - 1) / kMaxScaleSamples);
      work.clear();
      for (size_t k = 0; k + 1 < n; k += stride) work.push_back(y[k + 1] - y[k]);
      double median_first = 0.0;
      const double first_scale = robust_scale(work, &median_first);
      const double white_r = 0.5 * first_scale * first_scale;
      const double expected = std::sqrt(2.0 * white_r / static_cast<double>(W));
      const double ratio = expected > 0.0 ? scale / expected : 0.0;
      if (scale > kMotionSize[c / 3] && ratio > pervasive_ratio) {
        pervasive_ratio = ratio;
        pervasive = {ratio, scale, 0.0, window_s, c};
      }
    }
  }

  MotionCheck check;
  if (strongest.channel >= 0 && strongest.z > kMovedZ &&
      strongest.size > kMotionSize[strongest.channel / 3]) {
    check.moved = true;
    check.description =
        format("the unit moved at t = %.1f s after the start: the %.0f s mean of ", strongest.t_s,
               strongest.window_s) +
        channel_name(strongest.channel) + format(" changed by %.3g ", strongest.size) +
        channel_unit(strongest.channel) +
        format(", %.0f times its scatter at rest", strongest.z);
  } else if (pervasive.channel >= 0 && pervasive_ratio > kPervasiveRatio) {
    check.moved = true;
    check.description = std::string("the unit moved throughout the recording: the 1 s means of ") +
                        channel_name(pervasive.channel) + format(" scatter by %.3g ", pervasive.size) +
                        channel_unit(pervasive.channel) +
                        format(", %.0f times what its white noise explains", pervasive_ratio);
  } else if (strongest.channel >= 0 && strongest.z > kDisturbedZ) {
    check.disturbed = true;
    check.description =
        format("a disturbance at t = %.1f s after the start: the %.0f s mean of ", strongest.t_s,
               strongest.window_s) +
        channel_name(strongest.channel) + format(" changed by %.3g ", strongest.size) +
        channel_unit(strongest.channel) +
        format(", %.0f times its scatter at rest (a knock?); the estimates include it",
               strongest.z);
  }
  return check;
}

}  // namespace vic
