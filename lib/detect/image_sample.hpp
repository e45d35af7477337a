// Bilinear grey-level sampling at sub-pixel positions (the top-left pixel's centre at (0, 0)).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

#include <opencv2/core.hpp>

namespace vic {

// The grey level of a CV_8UC1 image at uv; false (value unset) when uv is not inside the square
// spanned by the outermost pixel centres.
inline bool sample_bilinear(const cv::Mat& gray, const Eigen::Vector2d& uv, double* value) {
  if (!(uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() <= gray.cols - 1 && uv.y() <= gray.rows - 1)) {
    return false;
  }
  const int x0 = std::min(static_cast<int>(uv.x()), gray.cols - 2);
  const int y0 = std::min(static_cast<int>(uv.y()), gray.rows - 2);
  const double fx = uv.x() - x0, fy = uv.y() - y0;
  const uint8_t* r0 = gray.ptr<uint8_t>(y0);
  const uint8_t* r1 = gray.ptr<uint8_t>(y0 + 1);
  *value = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
           fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  return true;
}

}  // namespace vic
