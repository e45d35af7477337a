// Kalibr's imu.yaml as `vic noise` writes it: comment lines, the five noise keys (io/kalibr_yaml's
// imu_yaml) and `rostopic: /imu0`, which kalibr_calibrate_imu_camera requires (read_imu_yaml
// ignores it).
#pragma once

#include <string>
#include <vector>

#include "models/imu_model.hpp"

namespace vic {

// The file's text; each comment line is written as "#" + line (a line must not hold a newline).
std::string imu_yaml_with_comments(const ImuNoise& noise, const std::vector<std::string>& comments);

// Writes that text to `path` atomically (vic::write_file_atomic). Throws vic::Error(VIC_ERROR_IO).
void write_imu_yaml(const std::string& path, const ImuNoise& noise,
                    const std::vector<std::string>& comments);

}  // namespace vic
