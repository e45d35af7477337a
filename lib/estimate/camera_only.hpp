// The camera-only consistency check that runs before the batch solve (Nikolic 2016 Sec. V-A-3:
// "spurious target point detections were discarded prior to calibration based on a consistency
// check using camera observations alone").
//
// Each frame's target pose is fitted to its corners alone (detect/pose_fit.hpp: plane homography,
// then Gauss-Newton with Huber weights). The corner noise is estimated from all frames' residuals
// robustly (the median of |e| is sigma sqrt(2 ln 2) for 2-D Gaussian errors, each residual scaled by
// sqrt(2n / (2n - 6)) for the 6 pose parameters fitted to a frame's n corners). A corner whose
// residual exceeds outlier_sigmas x sigma is spurious: it is removed and its frame refitted, until no
// residual exceeds the bound. A frame left with fewer than min_corners corners, or whose pose cannot
// be fitted, is dropped. The final sigma is the RMS of the inliers' residuals per degree of freedom:
//   sigma^2 = sum |e|^2 / sum (2 n_k - 6).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "models/camera.hpp"
#include "models/dataset.hpp"

namespace vic {

struct CameraOnlyOptions {
  double outlier_sigmas = 5.0;
  int min_corners = 6;
  // Corner noise (px per axis) to use for the outlier bound; 0: estimated as above.
  double pixel_sigma_px = 0.0;
};

// The check as both backends run it: CalibrationOptions::pixel_sigma_px and
// outlier_rejection_sigmas (0: no bound, every corner kept).
CameraOnlyOptions camera_only_options(double pixel_sigma_px, double outlier_rejection_sigmas);

struct FramePoseFit {
  bool valid = false;
  Eigen::Matrix3d R_T_C = Eigen::Matrix3d::Identity();  // camera attitude in the target frame
  Eigen::Vector3d p_T_C = Eigen::Vector3d::Zero();      // camera position in the target frame
  std::vector<int> inliers;                             // indices into the frame's observations
  double rms_px = 0.0;                                  // per coordinate, over the inliers
};

struct CameraOnlyFit {
  std::vector<FramePoseFit> frames;  // one per input frame
  double sigma_px = 0.0;             // estimated (or the given) corner noise, px per axis
  int removed_corners = 0;           // spurious detections removed from frames that were kept
  int dropped_frames = 0;            // frames without a usable pose
  int dropped_frame_corners = 0;     // corners of the dropped frames
};

// Throws nothing; a dataset where no frame gives a pose returns all frames invalid.
CameraOnlyFit fit_camera_only(const CameraModel& camera, const std::vector<Frame>& frames,
                              const CameraOnlyOptions& options);

}  // namespace vic
