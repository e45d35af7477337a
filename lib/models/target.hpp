// Calibration target geometry: Kalibr's AprilGrid and checkerboard (conventions "Dataset folder").
#pragma once

#include <Eigen/Core>
#include <array>

#include "vic/vic.h"

namespace vic {

struct Target {
  vic_target_type type = VIC_TARGET_APRILGRID;
  int rows = 6;              // AprilGrid: tagRows; checkerboard: inner-corner rows (targetRows)
  int cols = 6;              // AprilGrid: tagCols; checkerboard: inner-corner cols (targetCols)
  double tag_size = 0.088;   // AprilGrid: black square's edge (m)
  double tag_spacing = 0.3;  // AprilGrid: gap / tagSize
  int border_bits = 2;       // AprilGrid: black border width in bits (1 or 2)
  double row_spacing = 0.0;  // checkerboard (m)
  double col_spacing = 0.0;  // checkerboard (m)

  static Target aprilgrid(int tag_rows, int tag_cols, double tag_size, double tag_spacing,
                          int border_bits = 2);
  static Target checkerboard(int rows, int cols, double row_spacing, double col_spacing);

  // Throws vic::Error(VIC_ERROR_BAD_INPUT) with a reason if a size is non-positive or out of range.
  void validate() const;
  // Number of point ids: (2 rows) x (2 cols) for an AprilGrid, rows x cols for a checkerboard.
  int num_points() const;
  bool valid_id(int id) const { return id >= 0 && id < num_points(); }
  // Position in the target frame T (z = 0) of point `id` (Kalibr's layout); throws
  // vic::Error(VIC_ERROR_INVALID_ARGUMENT) for an id outside [0, num_points()).
  Eigen::Vector3d point(int id) const;
  // AprilGrid: the ids of tag `tag`'s corners (lower-left, lower-right, upper-right, upper-left);
  // throws vic::Error(VIC_ERROR_INVALID_ARGUMENT) for a checkerboard or a tag outside [0, num_tags()).
  std::array<int, 4> tag_corner_ids(int tag) const;
  int num_tags() const { return type == VIC_TARGET_APRILGRID ? rows * cols : 0; }
};

}  // namespace vic
