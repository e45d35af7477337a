#include "sim/static_imu.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "sim/random_stream.hpp"

namespace vic {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFlickerProcessesPerDecade = 3;

// First-order Gauss-Markov processes whose log-uniform sum approximates flicker noise (header).
struct FlickerBank {
  std::vector<double> phi;    // exp(-dt / T_i)
  std::vector<double> drive;  // sqrt(1 - phi^2) sigma: std of the per-step drive
  std::vector<double> state;
};

FlickerBank make_flicker_bank(double B, double dt, double tau_min, double tau_max,
                              RandomStream& stream) {
  FlickerBank bank;
  if (B <= 0.0) return bank;
  const double spacing = std::pow(10.0, 1.0 / kFlickerProcessesPerDecade);
  const int count =
      1 + static_cast<int>(std::floor(kFlickerProcessesPerDecade * std::log10(tau_max / tau_min)));
  const double sigma = std::sqrt(std::log(spacing) * B * B / kPi);
  for (int i = 0; i < count; ++i) {
    const double T = tau_min * std::pow(spacing, i);
    const double phi = std::exp(-dt / T);
    bank.phi.push_back(phi);
    bank.drive.push_back(std::sqrt(1.0 - phi * phi) * sigma);
    bank.state.push_back(sigma * stream.normal());  // stationary start
  }
  return bank;
}

void check_triad(const StaticTriadNoise& n, const char* name) {
  const bool finite = n.noise_density.allFinite() && n.random_walk.allFinite() &&
                      n.bias_instability.allFinite() && n.rate_ramp.allFinite() &&
                      n.initial_bias.allFinite();
  const bool non_negative = (n.noise_density.array() >= 0.0).all() &&
                            (n.random_walk.array() >= 0.0).all() &&
                            (n.bias_instability.array() >= 0.0).all();
  if (!finite || !non_negative) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                std::string("static IMU simulator: ") + name +
                    " noise strengths must be finite and non-negative");
  }
}

// One triad's generator: white noise, bias random walk, flicker bank and ramp of each axis.
class TriadGenerator {
 public:
  TriadGenerator(const StaticTriadNoise& noise, const Eigen::Vector3d& signal, double rate_hz,
                 double tau_min, double tau_max, uint64_t seed, SimStream white_stream,
                 SimStream walk_stream, SimStream flicker_stream)
      : white_(seed, white_stream), walk_(seed, walk_stream), flicker_stream_(seed, flicker_stream),
        signal_(signal), ramp_(noise.rate_ramp), bias_(noise.initial_bias) {
    const double dt = 1.0 / rate_hz;
    white_std_ = noise.noise_density * std::sqrt(rate_hz);  // conventions: density sqrt(rate)
    walk_std_ = noise.random_walk * std::sqrt(dt);           // conventions: random_walk sqrt(dt)
    for (int i = 0; i < 3; ++i) {
      flicker_[i] = make_flicker_bank(noise.bias_instability[i], dt, tau_min, tau_max, flicker_stream_);
    }
  }

  // The sample at t_s (s since the first sample); advances the random processes by one step.
  Eigen::Vector3d next(double t_s) {
    Eigen::Vector3d y = signal_ + bias_ + ramp_ * t_s;
    for (int i = 0; i < 3; ++i) y[i] += white_std_[i] * white_.normal();
    for (int i = 0; i < 3; ++i) bias_[i] += walk_std_[i] * walk_.normal();  // b_{k+1} = b_k + w_k
    for (int i = 0; i < 3; ++i) {
      FlickerBank& f = flicker_[i];
      for (size_t p = 0; p < f.state.size(); ++p) {
        y[i] += f.state[p];
        f.state[p] = f.phi[p] * f.state[p] + f.drive[p] * flicker_stream_.normal();
      }
    }
    return y;
  }

 private:
  RandomStream white_, walk_, flicker_stream_;
  Eigen::Vector3d signal_, ramp_, bias_;
  Eigen::Vector3d white_std_, walk_std_;
  FlickerBank flicker_[3];
};

}  // namespace

StaticImuConfig static_imu_config_from(const ImuNoise& noise, double duration_s, uint64_t seed) {
  StaticImuConfig config;
  config.seed = seed;
  config.duration_s = duration_s;
  config.rate_hz = noise.update_rate;
  config.gyro.noise_density.setConstant(noise.gyroscope_noise_density);
  config.gyro.random_walk.setConstant(noise.gyroscope_random_walk);
  config.accel.noise_density.setConstant(noise.accelerometer_noise_density);
  config.accel.random_walk.setConstant(noise.accelerometer_random_walk);
  return config;
}

std::vector<ImuSample> simulate_static_imu(const StaticImuConfig& config) {
  if (!(config.rate_hz > 0.0) || !(config.duration_s > 0.0) || !std::isfinite(config.rate_hz) ||
      !std::isfinite(config.duration_s)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                "static IMU simulator: rate_hz and duration_s must be positive");
  }
  check_triad(config.gyro, "gyro");
  check_triad(config.accel, "accel");
  const bool has_flicker = (config.gyro.bias_instability.array() > 0.0).any() ||
                           (config.accel.bias_instability.array() > 0.0).any();
  if (has_flicker && !(config.flicker_tau_min_s > 0.0 &&
                       config.flicker_tau_max_s >= config.flicker_tau_min_s)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                "static IMU simulator: the flicker band needs 0 < flicker_tau_min_s <= "
                "flicker_tau_max_s");
  }

  TriadGenerator gyro(config.gyro, config.w_B, config.rate_hz, config.flicker_tau_min_s,
                      config.flicker_tau_max_s, config.seed, SimStream::kGyroNoise,
                      SimStream::kGyroBiasWalk, SimStream::kGyroBiasInstability);
  TriadGenerator accel(config.accel, config.a_B, config.rate_hz, config.flicker_tau_min_s,
                       config.flicker_tau_max_s, config.seed, SimStream::kAccelNoise,
                       SimStream::kAccelBiasWalk, SimStream::kAccelBiasInstability);
  const double dt = 1.0 / config.rate_hz;
  const size_t n = static_cast<size_t>(std::floor(config.duration_s * config.rate_hz)) + 1;
  std::vector<ImuSample> samples(n);
  for (size_t k = 0; k < n; ++k) {
    const double t_s = static_cast<double>(k) * dt;
    ImuSample& s = samples[k];
    s.t_ns = config.t0_ns + static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 * dt));
    s.gyro = gyro.next(t_s);
    s.accel = accel.next(t_s);
  }
  return samples;
}

}  // namespace vic
