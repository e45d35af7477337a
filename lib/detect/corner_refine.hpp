// Sub-pixel refinement of X-junctions (the AprilGrid's grid corners, a checkerboard's inner corners)
// at full resolution, pixel centres at integer coordinates (conventions "Pixel coordinates").
//
// Gradient orthogonality (the principle of OpenCV's cornerSubPix): at a junction q of straight
// edges, the image gradient g_i at every pixel p_i near q is orthogonal to p_i - q, so q minimises
//   sum_i w_i (g_i . (p_i - q))^2,   i.e.   q = (sum_i w_i g_i g_i^T)^-1 sum_i w_i g_i g_i^T p_i,
// iterated with the window re-centred on q. The window is described in the target's own
// coordinates around the junction, so that it can follow the part of the pattern that is known
// whatever the tag's code: pixel p_i has local coordinates (a, b) = A^-1 (p_i - q), A's columns being
// the image displacement per unit along the target's two axes at q; it is used when |a|, |b| <=
// extent and not (a > interior and b > interior) (the quadrant a, b > 0 holding a tag's code
// beyond its border), with the weight w_i = (1 - a^2 / extent^2) (1 - b^2 / extent^2), which
// vanishes at the window's edge so that pixels enter and leave it smoothly as q moves. g_i: central
// differences. A window whose gradients do not span two directions is no junction.
#pragma once

#include <Eigen/Core>
#include <limits>

#include <opencv2/core.hpp>

namespace vic {

struct JunctionWindow {
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();  // px per unit along the target's axes a, b
  double extent = 1.0;                              // units
  double interior = std::numeric_limits<double>::infinity();  // units; see the file comment
};

constexpr int kMinHalfWindow = 2;   // px: a window narrower than this is not used
constexpr int kMaxHalfWindow = 15;  // px: the window is clipped to this half width

// Refines *uv (in: within about the window's half width of the junction; out: the junction).
// Near the image's edge the window is cut by it. Returns false, leaving *uv unspecified, when the
// window is narrower than kMinHalfWindow, the estimate comes within kMinHalfWindow + 1 px of the
// image's edge or leaves the window, or the gradients do not make a junction.
bool refine_xjunction(const cv::Mat& gray, const JunctionWindow& window, Eigen::Vector2d* uv);

}  // namespace vic
