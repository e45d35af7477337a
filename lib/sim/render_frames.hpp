// The images of a simulation (SimConfig::images, `vic simulate --images`): every camera frame
// (sim_camera_stamps_ns, the target in view or not) as the TRUE camera sees the printed target
// (render.hpp): row v at the IMU-clock time t_cam + timeshift_cam_imu + (v - H/2) line_delay
// (conventions "Time"), with the configuration's image effects (image_blur_px, image_noise,
// image_vignetting; no noise when noise_free). The image of stamp t is mav0/cam0/data/<t>.png, so
// that detection -> calibration can be tested end to end against the simulator's truth.
#pragma once

#include <string>
#include <vector>

#include "models/dataset.hpp"
#include "sim/simulator.hpp"

namespace vic {

// The images data.csv names: one per camera stamp, in order.
std::vector<ImageRef> sim_image_refs(const SimConfig& config);

// Renders the images of out.dataset's cam0 (its `images`) and writes each to
// out_dir/mav0/cam0/data/ atomically, frames in parallel on every core (the files do not depend on
// the number of threads). Throws vic::Error(VIC_ERROR_IO) when a file cannot be written.
void write_sim_images(const SimOutput& out, const std::string& out_dir);

}  // namespace vic
