// The camera a simulated dataset's camchain.yaml states: the true camera with CamchainError applied
// (a wrong focal length, principal point or distortion, as a mis-calibrated camchain would have).
#pragma once

#include <memory>

#include "models/camera.hpp"
#include "sim/sim_config.hpp"

namespace vic {

// Focal lengths (for Scaramuzza: the affine s_x, s_theta, s_y of Hol 2010 eq. 13) times focal_scale,
// principal point plus principal_point_offset_px, distortion coefficients plus distortion_delta.
// Throws vic::Error(VIC_ERROR_BAD_INPUT, reason) if distortion_delta has the wrong length or the
// result is not a valid camera.
std::unique_ptr<CameraModel> apply_camchain_error(const CameraModel& truth, const CamchainError& error);

}  // namespace vic
