// EuRoC/ASL dataset folders (conventions "Dataset folder"):
//   DATASET/mav0/imu0/data.csv     #timestamp [ns],w_RS_S_x..z [rad s^-1],a_RS_S_x..z [m s^-2]
//   DATASET/mav0/camN/data.csv     #timestamp [ns],filename   (images in mav0/camN/data/)
//   DATASET/mav0/camN/corners.csv  #timestamp [ns],point_id,u [px],v [px],x [m],y [m],z [m]
//   DATASET/camchain.yaml, imu.yaml, target.yaml   (Kalibr formats, see io/kalibr_yaml.hpp)
// Every malformed input is vic::Error(VIC_ERROR_BAD_INPUT, "FILE:LINE: reason").
#pragma once

#include <string>
#include <vector>

#include "models/dataset.hpp"

namespace vic {

// Kalibr files to use in place of the folder's own (Kalibr's --cam, --imu, --target); "" = the
// folder's file.
struct DatasetFiles {
  std::string camchain, imu, target;
};

// Loads a dataset folder. Required: the folder, mav0/imu0/data.csv, the camchain, and for each of
// its cameras camN at least one of mav0/camN/data.csv and mav0/camN/corners.csv. The folder's own
// imu.yaml and target.yaml may be absent (has_imu_noise / has_target false); a file named in
// `overrides` must exist. Checks on top of each file's own format:
//  - corners.csv rows of a frame are contiguous, frames strictly increasing, a point id at most
//    once per frame, (u, v) at most 1/2 px outside the image's edge; with a target, each id is on it and
//    (x, y, z) agrees with the target's geometry within 1e-5 m;
//  - when data.csv also exists, every corner frame's stamp is one of its images'; without
//    corners.csv every image it names exists in mav0/camN/data/.
// Sets Dataset::root to `folder` and CameraStream::folder to `folder`/mav0/camN.
Dataset load_dataset(const std::string& folder, const DatasetFiles& overrides = {});

// mav0/imu0/data.csv: strictly increasing int64 ns stamps, gyro in rad/s (|w| <= 35 rad/s on every
// axis, beyond which the file is taken to be in deg/s), accel in m/s^2; at least one sample.
std::vector<ImuSample> load_imu_csv(const std::string& path);
// mav0/camN/data.csv: strictly increasing stamps and non-empty file names. With `image_folder`
// not empty, each named file must exist in it.
std::vector<ImageRef> load_images_csv(const std::string& path, const std::string& image_folder = "");
// mav0/camN/corners.csv grouped into frames, with the corner checks of load_dataset. `target`
// (nullptr: ids and positions unchecked) and `images` (nullptr: stamps unchecked) are optional.
std::vector<Frame> load_corners_csv(const std::string& path, const CameraModel& camera,
                                    const Target* target, const std::vector<ImageRef>* images);

// Writes one camera's frames as `path` (its mav0/camN/corners.csv) atomically, in the format and with
// the checks of write_dataset (`target`: nullptr leaves ids and positions unchecked).
void write_corners_csv(const CameraStream& stream, const Target* target, const std::string& path);

// Writes the dataset in the same layout under `folder` (created if missing), each file atomically:
// mav0/imu0/data.csv, per camera mav0/camN/data.csv (when it has images) and mav0/camN/corners.csv
// (when it has frames, or has no images), camchain.yaml, imu.yaml (when has_imu_noise) and
// target.yaml (when has_target). Numbers are written as shortest round-trip decimals, so loading
// the folder gives back the same dataset exactly. Image files are not copied. Throws
// vic::Error(VIC_ERROR_BAD_INPUT) for a dataset that the layout cannot hold or that would not load
// back (no camera, cameras not named cam0, cam1, ..., a camera without a model, a non-finite value,
// stamps not increasing) before writing anything, and VIC_ERROR_IO when a file cannot be written.
void write_dataset(const Dataset& dataset, const std::string& folder);

}  // namespace vic
