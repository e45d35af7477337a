// Checkerboard detection with OpenCV, with one id order in every frame (Kalibr issue #608).
//
// cv::findChessboardCorners finds the rows x cols inner corners as a grid, but which grid corner is
// id 0 is ambiguous up to the board's symmetries. The labelling is fixed by, in order:
//   1. handedness: seen from its printed side, the target's x (along a row of ids) and y (down a
//      column) axes map to image directions with the orientation of u and v (the target's z axis
//      points into the board, OpenCV's convention); mirrored labellings are discarded;
//   2. colour: the square bounded by ids 0, 1, cols and cols + 1 is black (render_pattern.hpp).
//      This decides the 180-degree ambiguity when rows + cols is odd and the 90-degree one of a
//      square board when cols is odd;
//   3. what colour cannot decide (a symmetric board): the labelling whose x axis points most nearly
//      along +u in the image, which stays the same while the board turns less than 90 degrees
//      (45 for the 90-degree ambiguity of a square board with even cols) in the image.
// Corners are then refined as X-junctions within kWindowSquares squares of the corner along the
// grid's axes (corner_refine.hpp), and checked as detector.hpp describes, each corner a
// group.
#pragma once

#include <memory>
#include <vector>

#include "detect/detector.hpp"

namespace vic {

class CheckerboardDetector : public TargetDetector {
 public:
  static constexpr double kWindowSquares = 0.7;  // refinement window, in squares
  static constexpr double kNeighbourhoodSquares = 1.6;  // target_model.hpp's radius, in squares
  CheckerboardDetector(const Target& target, std::shared_ptr<const CameraModel> camera,
                       const DetectOptions& options);

  Detection detect(const cv::Mat& gray) override;

 private:
  // For each id r * cols + c, the index of its corner in OpenCV's output. False if no labelling
  // passes the handedness test.
  bool label(const cv::Mat& gray, const std::vector<cv::Point2f>& grid,
             std::vector<int>* corner_of_id) const;

  Target target_;
  std::shared_ptr<const CameraModel> camera_;
  DetectOptions options_;
};

}  // namespace vic
