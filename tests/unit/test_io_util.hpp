// Shared helpers of the test_io_*.cpp tests: a per-test temporary folder, small files written into
// it, a minimal valid dataset, and the bad-input assertion (status + "FILE:LINE: " prefix + one line).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "models/dataset.hpp"

namespace vic::test {

namespace fs = std::filesystem;

// Runs f and expects vic::Error(VIC_ERROR_BAD_INPUT) whose one-line message starts with `prefix`
// (and contains `phrase` when it is not empty).
template <typename F>
void expect_bad_input(F&& f, const std::string& prefix, const std::string& phrase = "") {
  try {
    f();
    ADD_FAILURE() << "no error; expected a message starting with " << prefix;
  } catch (const vic::Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT) << message;
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message: " << message << "\nexpected prefix: " << prefix;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    if (!phrase.empty()) EXPECT_NE(message.find(phrase), std::string::npos) << message;
  }
}

// A 2x2 AprilGrid, tagSize 0.1, tagSpacing 0.3: Kalibr's layout gives point id r * 4 + c at
// x = floor(c/2) * 0.13 + (c mod 2) * 0.1 (y likewise with r), written out here by hand.
inline std::string minimal_corner_position(int id) {
  static const char* kCoordinate[4] = {"0", "0.1", "0.13", "0.23"};
  return std::string(kCoordinate[id % 4]) + "," + kCoordinate[id / 4] + ",0";
}

// The text of each file of a small valid dataset (3 IMU samples, one camera with two frames).
struct MinimalDataset {
  std::string imu_csv =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
      "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
      "1000000000,0.01,-0.02,0.03,9.8,0.1,-0.2\n"
      "1005000000,0.02,-0.02,0.03,9.7,0.1,-0.2\n"
      "1010000000,0.03,-0.02,0.03,9.6,0.1,-0.2\n";
  std::string camchain =
      "cam0:\n"
      "  camera_model: pinhole\n"
      "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
      "  distortion_model: radtan\n"
      "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
      "  resolution: [752, 480]\n"
      "  rostopic: /cam0/image_raw\n";
  std::string imu_yaml =
      "rostopic: /imu0\n"
      "accelerometer_noise_density: 2.0e-3\n"
      "accelerometer_random_walk: 3.0e-3\n"
      "gyroscope_noise_density: 1.6968e-04\n"
      "gyroscope_random_walk: 1.9393e-05\n"
      "update_rate: 200.0\n";
  std::string target_yaml =
      "target_type: 'aprilgrid'\n"
      "tagCols: 2\n"
      "tagRows: 2\n"
      "tagSize: 0.1\n"
      "tagSpacing: 0.3\n";
  std::string corners_csv =
      "#timestamp [ns],point_id,u [px],v [px],x [m],y [m],z [m]\n"
      "1002000000,0,100.5,200.25," + minimal_corner_position(0) + "\n"
      "1002000000,5,110.5,210.25," + minimal_corner_position(5) + "\n"
      "1002000000,15,120.5,220.25," + minimal_corner_position(15) + "\n"
      "1007000000,0,101.5,201.25," + minimal_corner_position(0) + "\n"
      "1007000000,6,111.5,211.25," + minimal_corner_position(6) + "\n";
};

// A fresh folder under the system's temporary directory, removed when the test ends.
class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("vic_io_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& relative) const { return (dir_ / relative).string(); }

  // Writes `text` to dir/relative, creating its folders.
  std::string write(const std::string& relative, const std::string& text) const {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // Writes the dataset's files into the test's folder and returns the folder.
  std::string write_minimal(const MinimalDataset& d = {}) const {
    write("mav0/imu0/data.csv", d.imu_csv);
    write("camchain.yaml", d.camchain);
    write("imu.yaml", d.imu_yaml);
    write("target.yaml", d.target_yaml);
    write("mav0/cam0/corners.csv", d.corners_csv);
    return dir_.string();
  }

  fs::path dir_;
};

}  // namespace vic::test
