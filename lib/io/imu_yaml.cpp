#include "io/imu_yaml.hpp"

#include "common/error.hpp"
#include "io/atomic_file.hpp"
#include "io/kalibr_yaml.hpp"

namespace vic {

std::string imu_yaml_with_comments(const ImuNoise& noise, const std::vector<std::string>& comments) {
  std::string text;
  for (const std::string& comment : comments) {
    if (comment.find_first_of("\r\n") != std::string::npos) {
      throw Error(VIC_ERROR_INTERNAL, "imu.yaml comment holds a line break");
    }
    text += "#" + comment + "\n";
  }
  text += imu_yaml(noise);
  text += "rostopic: /imu0\n";
  return text;
}

void write_imu_yaml(const std::string& path, const ImuNoise& noise,
                    const std::vector<std::string>& comments) {
  write_file_atomic(path, imu_yaml_with_comments(noise, comments));
}

}  // namespace vic
