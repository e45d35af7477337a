// The in-memory dataset that detection, I/O and the simulator produce and both estimators consume.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "models/camera.hpp"
#include "models/imu_model.hpp"
#include "models/target.hpp"

namespace vic {

struct ImuSample {
  int64_t t_ns = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, IMU frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2, IMU frame
};

// One target point seen in one frame.
struct Observation {
  int32_t point_id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();   // px, top-left pixel centre at (0, 0)
  Eigen::Vector3d p_T = Eigen::Vector3d::Zero();  // m, target frame
};

// A camera frame with at least one observation (frames without the target are not kept).
struct Frame {
  int64_t t_ns = 0;  // camera clock; mid-exposure for a global shutter
  std::vector<Observation> observations;
};

// An image named in mavN/camN/data.csv.
struct ImageRef {
  int64_t t_ns = 0;
  std::string filename;  // relative to mav0/camN/data/
};

struct CameraStream {
  std::string name = "cam0";
  std::shared_ptr<const CameraModel> model;
  std::vector<Frame> frames;        // increasing t_ns
  std::vector<ImageRef> images;     // from data.csv (may be empty for corner-only datasets)
  std::string folder;               // mav0/camN of a loaded dataset ("" when built in memory)
};

struct Dataset {
  std::vector<ImuSample> imu;       // strictly increasing t_ns
  std::vector<CameraStream> cameras;
  Target target;
  bool has_target = false;
  ImuNoise imu_noise;
  bool has_imu_noise = false;
  std::string root;                 // folder it was loaded from ("" when built in memory)
};

}  // namespace vic
