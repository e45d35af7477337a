// Kalibr's YAML files: camchain.yaml (and camchain-imucam.yaml), imu.yaml and target.yaml, read
// with line-numbered checks and written in Kalibr's layout so that read(write(x)) == x exactly.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/camera.hpp"
#include "models/imu_model.hpp"
#include "models/target.hpp"

namespace vic {

// One camN entry of a camchain. The optional fields are what kalibr_calibrate_imu_camera adds
// (camchain-imucam.yaml) and what kalibr_calibrate_cameras writes for cam1, cam2, ...
struct CamchainCamera {
  std::string name;                              // "cam0", "cam1", ...
  std::shared_ptr<const CameraModel> model;
  std::optional<Eigen::Matrix4d> T_cam_imu;      // maps IMU-frame points into this camera's frame
  std::optional<Eigen::Matrix4d> T_cn_cnm1;      // maps camera n-1's frame into camera n's
  std::optional<double> timeshift_cam_imu;       // s, t_imu = t_cam + timeshift_cam_imu
  std::optional<std::vector<int>> cam_overlaps;  // indices of the cameras whose views overlap this one's
  std::string rostopic;                          // "" when absent
};

// Reads cam0, cam1, ... (consecutive from cam0, at least one); other top-level keys are ignored.
// Per camera: camera_model, intrinsics, distortion_model, distortion_coeffs (may be omitted for
// distortion_model none), resolution [width, height]; optional T_cam_imu, T_cn_cnm1,
// timeshift_cam_imu, cam_overlaps, rostopic (other keys ignored).
std::vector<CamchainCamera> read_camchain_yaml(const std::string& path);
// Reads the five noise keys of Kalibr's imu.yaml, each finite and > 0 (rostopic ignored): at the top
// level as Kalibr reads them, or under imu0 as Kalibr's calibrators write them (imu-*.yaml).
ImuNoise read_imu_yaml(const std::string& path);
// Reads target_type aprilgrid (tagRows, tagCols, tagSize, tagSpacing, optional tagBorderBits,
// default 2) or checkerboard (targetRows, targetCols, rowSpacingMeters, colSpacingMeters).
Target read_target_yaml(const std::string& path);

// The files' text. Numbers are written as shortest round-trip decimals.
std::string camchain_yaml(const std::vector<CamchainCamera>& cameras);
std::string imu_yaml(const ImuNoise& noise);
std::string target_yaml(const Target& target);

}  // namespace vic
