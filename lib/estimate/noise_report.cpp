#include "estimate/noise_report.hpp"

#include <cstdio>

#include "estimate/noise_static_check.hpp"
#include "vic/vic_version.h"

namespace vic {
namespace {

using nlohmann::ordered_json;

const char* const kAxisNames[3] = {"x", "y", "z"};

ordered_json interval(const double ci[2]) { return ordered_json::array({ci[0], ci[1]}); }

ordered_json axis_json(const NoiseAxisEstimate& a) {
  ordered_json j;
  j["mean"] = a.mean;
  j["noise_density"] = a.noise_density;
  j["noise_density_ci95"] = interval(a.noise_density_ci95);
  j["random_walk"] = a.random_walk;
  j["random_walk_ci95"] = interval(a.random_walk_ci95);
  j["random_walk_resolved"] = a.random_walk_resolved;
  j["bias_instability"] = a.allan.B;
  j["rate_ramp"] = a.allan.R;
  j["allan_fit"] = {{"noise_density", a.allan.N},
                    {"random_walk", a.allan.K},
                    {"bias_instability", a.allan.B},
                    {"rate_ramp", a.allan.R}};
  return j;
}

ordered_json triad_json(const NoiseTriadEstimate& t, const char* unit, bool random_walk_is_bound) {
  ordered_json j;
  j["unit"] = unit;
  j["worst_axis"] = {{"noise_density", kAxisNames[t.worst_noise_density_axis]},
                     {"random_walk", kAxisNames[t.worst_random_walk_axis]}};
  j["random_walk_is_upper_bound"] = random_walk_is_bound;
  ordered_json axes;
  for (int i = 0; i < 3; ++i) axes[kAxisNames[i]] = axis_json(t.axes[i]);
  j["axes"] = std::move(axes);
  return j;
}

ordered_json curves_json(const NoiseTriadEstimate& t) {
  ordered_json j;
  for (int i = 0; i < 3; ++i) {
    const NoiseAxisEstimate& a = t.axes[i];
    j[kAxisNames[i]] = {{"adev", a.adev},
                        {"adev_ci95_low", a.adev_ci95_low},
                        {"adev_ci95_high", a.adev_ci95_high},
                        {"edf", a.edf},
                        {"fit_adev", a.fit_adev},
                        {"model_adev", a.model_adev}};
  }
  return j;
}

std::string line(const char* fmt, const char* name, const double v[3]) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), fmt, name, v[0], v[1], v[2]);
  return buffer;
}

}  // namespace

ordered_json noise_identification_json(const NoiseIdentification& r) {
  ordered_json j;
  j["vic_version"] = std::to_string(VIC_VERSION_MAJOR) + "." + std::to_string(VIC_VERSION_MINOR) +
                     "." + std::to_string(VIC_VERSION_PATCH);
  j["gyroscope_noise_density"] = r.kalibr.gyroscope_noise_density;
  j["gyroscope_random_walk"] = r.kalibr.gyroscope_random_walk;
  j["accelerometer_noise_density"] = r.kalibr.accelerometer_noise_density;
  j["accelerometer_random_walk"] = r.kalibr.accelerometer_random_walk;
  j["update_rate"] = r.kalibr.update_rate;
  j["source"] = r.source;
  j["samples"] = r.samples;
  j["duration_s"] = r.duration_s;
  j["gyroscope"] = triad_json(r.gyro, channel_unit(0), r.gyroscope_random_walk_is_bound);
  j["accelerometer"] = triad_json(r.accel, channel_unit(3), r.accelerometer_random_walk_is_bound);
  j["allan"] = {{"tau_s", r.tau_s},
                {"gyroscope", curves_json(r.gyro)},
                {"accelerometer", curves_json(r.accel)}};
  j["warnings"] = r.warnings;
  return j;
}

std::vector<std::string> noise_identification_yaml_comments(const NoiseIdentification& r) {
  std::vector<std::string> lines;
  std::string source = r.source;
  for (char& c : source) {
    if (c == '\n' || c == '\r') c = '?';  // a comment is one line
  }
  char buffer[1024];
  std::snprintf(buffer, sizeof(buffer),
                " IMU noise identified by vic noise %d.%d.%d from %s (%zu samples, %.1f s at rest).",
                VIC_VERSION_MAJOR, VIC_VERSION_MINOR, VIC_VERSION_PATCH, source.c_str(), r.samples,
                r.duration_s);
  lines.push_back(buffer);
  lines.push_back(" The keys hold the worst axis of each triad (maximum likelihood on the raw samples).");
  lines.push_back(" Per axis (x, y, z), with 95 % intervals in vic noise --json:");
  const NoiseTriadEstimate* triads[2] = {&r.gyro, &r.accel};
  const char* names[2][2] = {{"gyroscope_noise_density", "gyroscope_random_walk"},
                             {"accelerometer_noise_density", "accelerometer_random_walk"}};
  for (int t = 0; t < 2; ++t) {
    double density[3], walk[3];
    for (int i = 0; i < 3; ++i) {
      density[i] = triads[t]->axes[i].noise_density;
      walk[i] = triads[t]->axes[i].random_walk;
    }
    lines.push_back(line("   %-28s %.4e %.4e %.4e", names[t][0], density));
    lines.push_back(line("   %-28s %.4e %.4e %.4e", names[t][1], walk));
  }
  for (const std::string& w : r.warnings) lines.push_back(" warning: " + w);
  return lines;
}

}  // namespace vic
