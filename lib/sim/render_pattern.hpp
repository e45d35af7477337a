// The printed calibration target as an albedo on the target plane (conventions "Dataset folder").
//
// AprilGrid (Kalibr): tag i at tag-row i / tagCols, tag-column i % tagCols is the black square
// [x0, x0 + tagSize] x [y0, y0 + tagSize], x0 = col (1 + tagSpacing) tagSize, y0 likewise with the row,
// divided into 6 + 2 border_bits cells a side: a black ring border_bits cells wide around the 6 x 6
// data cells of tag36h11 code i (libapriltag's codes and bit cells, 1 = white), upright (cell row 0,
// the top of the bitmap, toward +y). Black squares of edge tagSpacing tagSize fill every crossing of
// the gaps, so that each tag corner is an X-junction: [k (1 + s) S - s S, k (1 + s) S] for k = 0..cols
// in x, likewise in y.
// Checkerboard: square (i, j), i = 0..rows, j = 0..cols, covers [(j - 1) cs, j cs] x [(i - 1) rs, i rs]
// and is black when i + j is even, so that inner corner (r, c) sits at (c cs, r rs) and the square
// bounded by corners 0, 1, cols + 1 and cols is black.
// Both are printed on white paper reaching `margin` beyond the outermost black squares.
//
// The albedo is piecewise constant on the rectangles of a grid of cell boundaries; region() finds
// the rectangle through a uniform lookup table per axis (the renderer uses the region to tell
// uniform pixels from edge pixels).
#pragma once

#include <cstdint>
#include <vector>

#include "models/target.hpp"

namespace vic {

class TargetPattern {
 public:
  // margin_m < 0: one tagSize (AprilGrid) or one square (checkerboard).
  explicit TargetPattern(const Target& target, double margin_m = -1.0);

  static constexpr float kOffPaper = -1.0f;

  // Index of the constant-albedo rectangle holding (x, y) (m, target frame); equal indices mean
  // equal albedo. Points off the paper share one index.
  int32_t region(double x, double y) const;
  // 0 black, 1 white, kOffPaper off the paper.
  float albedo_of_region(int32_t region) const { return region_albedo_[region]; }
  float albedo(double x, double y) const { return albedo_of_region(region(x, y)); }

 private:
  // The albedo at (x, y) from the geometry itself (used once per rectangle to fill the table).
  float albedo_from_geometry(double x, double y) const;
  bool in_black_aprilgrid(double x, double y) const;
  bool in_black_checkerboard(double x, double y) const;

  Target target_;
  double paper_x0_, paper_x1_, paper_y0_, paper_y1_;
  std::vector<uint8_t> tag_white_;  // per tag, 6 x 6 data cells (row 0 at the bitmap's top): 1 white
  // The sorted cell boundaries along one axis, and for each bin of a uniform grid finer than the
  // narrowest cell the last boundary at or below the bin's start.
  struct Axis {
    std::vector<double> bounds;
    std::vector<int32_t> first;
    double origin = 0.0, inv_bin = 0.0;
    void index(std::vector<double> b);
    int32_t cell(double v) const;  // bounds[cell] <= v < bounds[cell + 1]
    int32_t cells() const { return static_cast<int32_t>(bounds.size()) - 1; }
  };
  Axis x_axis_, y_axis_;
  std::vector<float> region_albedo_;         // (y region) * (x regions) + (x region); last: off paper
};

}  // namespace vic
