// What vic noise writes: the JSON object and Kalibr's imu.yaml, read back with independent readers
// (yaml-cpp, the io room's read_imu_yaml).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "common/error.hpp"
#include "estimate/noise_identification.hpp"
#include "estimate/noise_report.hpp"
#include "io/imu_yaml.hpp"
#include "io/kalibr_yaml.hpp"
#include "sim/static_imu.hpp"

namespace vic {
namespace {

NoiseIdentification identified() {
  StaticImuConfig c = static_imu_config_from(ImuNoise{}, 120.0, 21);
  return identify_imu_noise(simulate_static_imu(c), "static/mav0/imu0/data.csv");
}

TEST(NoiseReport, JsonHasTheKalibrKeysAtTheTopAndPerAxisValues) {
  const NoiseIdentification r = identified();
  const nlohmann::ordered_json j = noise_identification_json(r);
  EXPECT_EQ(j.at("gyroscope_noise_density").get<double>(), r.kalibr.gyroscope_noise_density);
  EXPECT_EQ(j.at("gyroscope_random_walk").get<double>(), r.kalibr.gyroscope_random_walk);
  EXPECT_EQ(j.at("accelerometer_noise_density").get<double>(), r.kalibr.accelerometer_noise_density);
  EXPECT_EQ(j.at("accelerometer_random_walk").get<double>(), r.kalibr.accelerometer_random_walk);
  EXPECT_EQ(j.at("update_rate").get<double>(), r.kalibr.update_rate);
  EXPECT_EQ(j.at("samples").get<size_t>(), r.samples);
  EXPECT_EQ(j.at("source").get<std::string>(), "static/mav0/imu0/data.csv");
  const auto& gyro = j.at("gyroscope");
  EXPECT_EQ(gyro.at("unit").get<std::string>(), "rad/s");
  const std::string worst = gyro.at("worst_axis").at("noise_density").get<std::string>();
  EXPECT_EQ(gyro.at("axes").at(worst).at("noise_density").get<double>(),
            r.kalibr.gyroscope_noise_density);
  const auto& x = j.at("accelerometer").at("axes").at("x");
  EXPECT_EQ(x.at("noise_density_ci95").size(), 2u);
  EXPECT_EQ(x.at("random_walk_ci95").at(1).get<double>(), r.accel.axes[0].random_walk_ci95[1]);
  EXPECT_EQ(x.at("bias_instability").get<double>(), r.accel.axes[0].allan.B);
  EXPECT_EQ(x.at("allan_fit").at("random_walk").get<double>(), r.accel.axes[0].allan.K);
  const auto& allan = j.at("allan");
  EXPECT_EQ(allan.at("tau_s").size(), r.tau_s.size());
  for (const char* key : {"adev", "adev_ci95_low", "adev_ci95_high", "edf", "fit_adev", "model_adev"}) {
    EXPECT_EQ(allan.at("gyroscope").at("z").at(key).size(), r.tau_s.size()) << key;
  }
  EXPECT_EQ(j.at("warnings").size(), r.warnings.size());
}

TEST(NoiseReport, ImuYamlReadsBackExactlyAndCarriesRostopic) {
  const NoiseIdentification r = identified();
  const std::string text = imu_yaml_with_comments(r.kalibr, noise_identification_yaml_comments(r));
  EXPECT_EQ(text.rfind("# IMU noise identified by vic noise", 0), 0u) << text;
  const YAML::Node node = YAML::Load(text);
  EXPECT_EQ(node["gyroscope_noise_density"].as<double>(), r.kalibr.gyroscope_noise_density);
  EXPECT_EQ(node["accelerometer_random_walk"].as<double>(), r.kalibr.accelerometer_random_walk);
  EXPECT_EQ(node["update_rate"].as<double>(), 200.0);
  EXPECT_EQ(node["rostopic"].as<std::string>(), "/imu0");

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vic_test_noise_report_" + std::to_string(::getpid()));
  const std::string path = (dir / "imu.yaml").string();
  write_imu_yaml(path, r.kalibr, noise_identification_yaml_comments(r));
  const ImuNoise back = read_imu_yaml(path);
  EXPECT_EQ(back.gyroscope_noise_density, r.kalibr.gyroscope_noise_density);
  EXPECT_EQ(back.gyroscope_random_walk, r.kalibr.gyroscope_random_walk);
  EXPECT_EQ(back.accelerometer_noise_density, r.kalibr.accelerometer_noise_density);
  EXPECT_EQ(back.accelerometer_random_walk, r.kalibr.accelerometer_random_walk);
  EXPECT_EQ(back.update_rate, r.kalibr.update_rate);
  std::filesystem::remove_all(dir);
}

TEST(NoiseReport, CommentLinesStayComments) {
  EXPECT_THROW(imu_yaml_with_comments(ImuNoise{}, {"two\nlines"}), Error);
  NoiseIdentification r = identified();
  r.source = "a\nb.csv";  // a path with a line break stays on its comment line
  const std::string text = imu_yaml_with_comments(r.kalibr, noise_identification_yaml_comments(r));
  EXPECT_EQ(YAML::Load(text)["gyroscope_random_walk"].as<double>(), r.kalibr.gyroscope_random_walk);
}

}  // namespace
}  // namespace vic
