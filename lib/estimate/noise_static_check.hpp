// Checks that an IMU recording suits noise identification: its sampling, and that the unit stayed
// at rest.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "models/dataset.hpp"

namespace vic {

struct SamplingSummary {
  double rate_hz = 0.0;          // 1 / the mean of the regular intervals
  double duration_s = 0.0;       // last stamp - first stamp
  size_t gaps = 0;               // intervals longer than 1.5 times the median interval
  size_t missing_samples = 0;    // samples those gaps lack
  double longest_gap_s = 0.0;
  double longest_gap_at_s = 0.0; // its start, s after the first sample
};

// The sampling of `imu` (named `source` in messages). Throws vic::Error(VIC_ERROR_BAD_INPUT,
// "SOURCE: reason") for stamps that do not strictly increase or when gaps lack more than 1 % of
// the samples (the Allan variance needs uniform sampling). imu.size() >= 2.
SamplingSummary summarize_sampling(const std::vector<ImuSample>& imu, const std::string& source);

// The six channels gyro x, y, z, accel x, y, z as "gyro x" ... "accel z", with their units.
const char* channel_name(int channel);
const char* channel_unit(int channel);

struct MotionCheck {
  bool moved = false;       // the unit clearly moved
  bool disturbed = false;   // an excursion far beyond the static scatter that is not clearly motion
  std::string description;  // the channel, time and size of the strongest evidence
};

// Motion test on the means of consecutive windows of 1 s and of 10 s (each scale used when the
// record holds at least 20 windows). At rest, differences of adjacent window means scatter like
// sqrt(2 avar(window)); their robust scale s is 1.4826 times their median absolute deviation.
//  - excursion: a difference more than 50 s from the median, and larger than 0.01 rad/s (gyro) or
//    0.05 m/s^2 (accel): the unit was moved, tilted or carried;
//  - pervasive motion: s of the 1 s means more than 10 times what the channel's white noise alone
//    gives, sqrt(2 r / W) with r = (1.4826 MAD of first differences)^2 / 2 (from at most 1e5 of
//    them, evenly spread) and W samples a window,
//    and s above the same absolute sizes: the unit moved throughout;
//  - disturbed (a warning): an excursion beyond 10 s that is not motion by the rules above.
// channels[c] holds the n samples of channel c at rate_hz.
MotionCheck check_static(const std::array<std::vector<double>, 6>& channels, double rate_hz);

}  // namespace vic
