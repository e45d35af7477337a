#include "detect/checkerboard_detector.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include "detect/corner_refine.hpp"
#include "detect/image_sample.hpp"

namespace vic {
namespace {

// Mean grey level of the 3 x 3 px patch around p (bilinear; points off the image are skipped).
double patch_mean(const cv::Mat& gray, const Eigen::Vector2d& p) {
  double sum = 0.0;
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      double value;
      if (sample_bilinear(gray, p + Eigen::Vector2d(dx, dy), &value)) {
        sum += value;
        ++n;
      }
    }
  }
  return n > 0 ? sum / n : 0.0;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

CheckerboardDetector::CheckerboardDetector(const Target& target,
                                           std::shared_ptr<const CameraModel> camera,
                                           const DetectOptions& options)
    : target_(target), camera_(std::move(camera)), options_(options) {}

bool CheckerboardDetector::label(const cv::Mat& gray, const std::vector<cv::Point2f>& grid,
                                 std::vector<int>* corner_of_id) const {
  const int R = target_.rows, C = target_.cols;
  auto at = [&](int i, int j) {
    const cv::Point2f& p = grid[static_cast<size_t>(i * C + j)];
    return Eigen::Vector2d(p.x, p.y);
  };
  // Colour threshold: midway between the mean grey levels of the two square parities.
  double mean[2] = {0.0, 0.0};
  int count[2] = {0, 0};
  for (int i = 0; i + 1 < R; ++i) {
    for (int j = 0; j + 1 < C; ++j) {
      const Eigen::Vector2d centre = 0.25 * (at(i, j) + at(i, j + 1) + at(i + 1, j) + at(i + 1, j + 1));
      mean[(i + j) % 2] += patch_mean(gray, centre);
      ++count[(i + j) % 2];
    }
  }
  const bool colour_known = count[0] > 0 && count[1] > 0 &&
                            std::abs(mean[0] / count[0] - mean[1] / count[1]) > 10.0;
  const double threshold = colour_known ? 0.5 * (mean[0] / count[0] + mean[1] / count[1]) : 0.0;

  struct Candidate {
    std::vector<int> corner_of_id;
    bool black_first = false;
    double x_along_u = 0.0;  // cosine between the target's x axis and +u in the image
  };
  std::vector<Candidate> candidates;
  const int transposes = R == C ? 2 : 1;
  for (int t = 0; t < transposes; ++t) {
    for (int flip_r = 0; flip_r < 2; ++flip_r) {
      for (int flip_c = 0; flip_c < 2; ++flip_c) {
        Candidate cand;
        cand.corner_of_id.resize(static_cast<size_t>(R * C));
        for (int r = 0; r < R; ++r) {
          for (int c = 0; c < C; ++c) {
            const int a = flip_r ? R - 1 - r : r, b = flip_c ? C - 1 - c : c;
            cand.corner_of_id[static_cast<size_t>(r * C + c)] = t ? b * C + a : a * C + b;
          }
        }
        auto P = [&](int r, int c) {
          const cv::Point2f& p = grid[static_cast<size_t>(cand.corner_of_id[r * C + c])];
          return Eigen::Vector2d(p.x, p.y);
        };
        // 1. Handedness, summed over every square.
        double orientation = 0.0;
        for (int r = 0; r + 1 < R; ++r) {
          for (int c = 0; c + 1 < C; ++c) {
            orientation += cross2(P(r, c + 1) - P(r, c), P(r + 1, c) - P(r, c));
          }
        }
        if (!(orientation > 0.0)) continue;
        // 2. Colour of the square bounded by ids 0, 1, C, C + 1.
        cand.black_first =
            colour_known &&
            patch_mean(gray, 0.25 * (P(0, 0) + P(0, 1) + P(1, 0) + P(1, 1))) < threshold;
        // 3. Direction of the target's x axis in the image.
        Eigen::Vector2d x_axis = Eigen::Vector2d::Zero();
        for (int r = 0; r < R; ++r) x_axis += P(r, C - 1) - P(r, 0);
        cand.x_along_u = x_axis.x() / std::max(x_axis.norm(), 1e-12);
        candidates.push_back(std::move(cand));
      }
    }
  }
  if (candidates.empty()) return false;
  const bool any_black = std::any_of(candidates.begin(), candidates.end(),
                                     [](const Candidate& c) { return c.black_first; });
  const Candidate* best = nullptr;
  for (const Candidate& cand : candidates) {
    if (any_black && !cand.black_first) continue;
    if (best == nullptr || cand.x_along_u > best->x_along_u) best = &cand;
  }
  *corner_of_id = best->corner_of_id;
  return true;
}

Detection CheckerboardDetector::detect(const cv::Mat& gray) {
  detail::require_image(gray, *camera_);
  Detection out;
  const int R = target_.rows, C = target_.cols;
  std::vector<cv::Point2f> grid;
  const bool found = cv::findChessboardCorners(
      gray, cv::Size(C, R), grid,
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
  if (!found || grid.size() != static_cast<size_t>(R * C)) return out;  // kNoTarget
  std::vector<int> corner_of_id;
  if (!label(gray, grid, &corner_of_id)) {
    out.outcome = DetectionOutcome::kInconsistent;
    out.dropped_points = R * C;
    return out;
  }

  std::vector<Observation> points;
  std::vector<int> group;
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) {
      const cv::Point2f& g = grid[static_cast<size_t>(corner_of_id[r * C + c])];
      Observation o;
      o.point_id = r * C + c;
      o.p_T = target_.point(o.point_id);
      o.uv = Eigen::Vector2d(g.x, g.y);
      if (options_.refine_corners) {
        // The grid's axes at this corner, from its neighbours (one square each).
        auto corner_at = [&](int rr, int cc) {
          const cv::Point2f& p = grid[static_cast<size_t>(corner_of_id[rr * C + cc])];
          return Eigen::Vector2d(p.x, p.y);
        };
        const Eigen::Vector2d axis_c = c + 1 < C ? corner_at(r, c + 1) - o.uv : o.uv - corner_at(r, c - 1);
        const Eigen::Vector2d axis_r = r + 1 < R ? corner_at(r + 1, c) - o.uv : o.uv - corner_at(r - 1, c);
        JunctionWindow window;
        window.A.col(0) = axis_c;
        window.A.col(1) = axis_r;
        window.extent = kWindowSquares;
        if (!refine_xjunction(gray, window, &o.uv)) {
          ++out.dropped_points;
          continue;
        }
      }
      points.push_back(o);
      group.push_back(o.point_id);
    }
  }
  const double radius = kNeighbourhoodSquares * std::max(target_.row_spacing, target_.col_spacing);
  detail::check_consistency(*camera_, options_, std::move(points), std::move(group), (3 * R * C + 3) / 4,
                            radius, &out);
  return out;
}

}  // namespace vic
