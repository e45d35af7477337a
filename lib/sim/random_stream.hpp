// Deterministic random draws for the simulator. Each random effect draws from its own stream,
// seeded from (seed, stream id), so switching one effect on or off leaves the others' draws as
// they were. std::mt19937_64 and std::seed_seq are specified exactly by the C++ standard; the
// uniform and Gaussian draws are computed here (53-bit uniforms, Box-Muller) rather than with
// std::uniform_real_distribution / std::normal_distribution, whose algorithms the standard leaves
// to each library: a seed gives the same dataset with any standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace vic {

// The streams of the simulator's random effects; the values are part of the seed's meaning.
enum class SimStream : uint32_t {
  kGyroNoise = 1,
  kAccelNoise = 2,
  kGyroBiasWalk = 3,
  kAccelBiasWalk = 4,
  kGyroBiasInstability = 5,
  kAccelBiasInstability = 6,
  kPixelNoise = 7,
  kOutliers = 8,
  kImageNoise = 9,  // rendered images (sim/render.hpp)
};

class RandomStream {
 public:
  RandomStream(uint64_t seed, SimStream stream) {
    std::seed_seq sequence{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                           static_cast<uint32_t>(stream)};
    engine_.seed(sequence);
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log(u1) is finite
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * M_PI * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace vic
