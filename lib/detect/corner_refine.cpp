#include "detect/corner_refine.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace vic {
namespace {

constexpr int kMaxIterations = 20;
constexpr double kConverged = 1e-3;      // px
constexpr double kMinEigenRatio = 0.05;  // of sum w g g^T: two edge directions, not one

}  // namespace

bool refine_xjunction(const cv::Mat& gray, const JunctionWindow& window, Eigen::Vector2d* uv) {
  const Eigen::Matrix2d& A = window.A;
  if (!A.allFinite() || !(std::abs(A.determinant()) > 1e-9) || !(window.extent > 0.0)) return false;
  const Eigen::Matrix2d A_inv = A.inverse();
  // Half sides of the window's bounding box in pixels.
  const int rx = std::min(kMaxHalfWindow, static_cast<int>(std::ceil(window.extent * A.row(0).cwiseAbs().sum())));
  const int ry = std::min(kMaxHalfWindow, static_cast<int>(std::ceil(window.extent * A.row(1).cwiseAbs().sum())));
  if (rx < kMinHalfWindow || ry < kMinHalfWindow) return false;
  const double inv_extent2 = 1.0 / (window.extent * window.extent);

  const Eigen::Vector2d start = *uv;
  Eigen::Vector2d q = start;
  Eigen::Matrix2d M;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const int cx = static_cast<int>(std::lround(q.x())), cy = static_cast<int>(std::lround(q.y()));
    // Near the image's edge the window is cut by it (gradients need one pixel around).
    const int margin = kMinHalfWindow + 1;
    if (cx < margin || cy < margin || cx >= gray.cols - margin || cy >= gray.rows - margin) return false;
    const int x0 = std::max(cx - rx, 1), x1 = std::min(cx + rx, gray.cols - 2);
    const int y0 = std::max(cy - ry, 1), y1 = std::min(cy + ry, gray.rows - 2);
    M.setZero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int y = y0; y <= y1; ++y) {
      const uint8_t* row = gray.ptr<uint8_t>(y);
      const uint8_t* up = gray.ptr<uint8_t>(y - 1);
      const uint8_t* down = gray.ptr<uint8_t>(y + 1);
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d p(x, y);
        const Eigen::Vector2d ab = A_inv * (p - q);
        if (std::abs(ab.x()) > window.extent || std::abs(ab.y()) > window.extent) continue;
        if (ab.x() > window.interior && ab.y() > window.interior) continue;
        const Eigen::Vector2d g(0.5 * (row[x + 1] - row[x - 1]), 0.5 * (down[x] - up[x]));
        const double w = (1.0 - ab.x() * ab.x() * inv_extent2) * (1.0 - ab.y() * ab.y() * inv_extent2);
        const Eigen::Matrix2d wgg = w * g * g.transpose();
        M += wgg;
        b += wgg * p;
      }
    }
    const double det = M.determinant();
    if (!(det > 1e-9 * M.squaredNorm())) return false;
    const Eigen::Vector2d next = M.inverse() * b;
    if (!next.allFinite()) return false;
    const double step = (next - q).norm();
    q = next;
    if ((q - start).cwiseAbs().maxCoeff() > std::max(rx, ry)) return false;
    if (step < kConverged) break;
  }
  const Eigen::Vector2d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(M).eigenvalues();
  if (!(eigenvalues(0) > kMinEigenRatio * eigenvalues(1))) return false;
  *uv = q;
  return true;
}

}  // namespace vic
