#include "models/target.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"

namespace vic {
namespace {
constexpr int kTag36h11Codes = 587;      // distinct tag36h11 ids, so the most tags a grid can carry
constexpr int kMaxCheckerboardSide = 1000;
}  // namespace

Target Target::aprilgrid(int tag_rows, int tag_cols, double tag_size, double tag_spacing, int border_bits) {
  Target t;
  t.type = VIC_TARGET_APRILGRID;
  t.rows = tag_rows;
  t.cols = tag_cols;
  t.tag_size = tag_size;
  t.tag_spacing = tag_spacing;
  t.border_bits = border_bits;
  t.row_spacing = 0.0;
  t.col_spacing = 0.0;
  return t;
}

Target Target::checkerboard(int rows, int cols, double row_spacing, double col_spacing) {
  Target t;
  t.type = VIC_TARGET_CHECKERBOARD;
  t.rows = rows;
  t.cols = cols;
  t.tag_size = 0.0;
  t.tag_spacing = 0.0;
  t.border_bits = 0;
  t.row_spacing = row_spacing;
  t.col_spacing = col_spacing;
  return t;
}

void Target::validate() const {
  const auto fail = [](const std::string& reason) { throw Error(VIC_ERROR_BAD_INPUT, reason); };
  switch (type) {
    case VIC_TARGET_APRILGRID:
      if (rows < 1 || cols < 1) {
        fail("aprilgrid: tagRows and tagCols must be >= 1 (got " + std::to_string(rows) + "x" + std::to_string(cols) +
             ")");
      }
      if (static_cast<long>(rows) * cols > kTag36h11Codes) {
        fail("aprilgrid: " + std::to_string(rows) + "x" + std::to_string(cols) + " tags exceed the " +
             std::to_string(kTag36h11Codes) + " ids of tag36h11");
      }
      if (!(tag_size > 0.0) || !std::isfinite(tag_size)) fail("aprilgrid: tagSize must be a positive length (m)");
      if (!(tag_spacing > 0.0) || !std::isfinite(tag_spacing)) {
        fail("aprilgrid: tagSpacing (gap / tagSize) must be positive");
      }
      if (border_bits != 1 && border_bits != 2) {
        fail("aprilgrid: tagBorderBits must be 1 or 2 (got " + std::to_string(border_bits) + ")");
      }
      return;
    case VIC_TARGET_CHECKERBOARD:
      if (rows < 2 || cols < 2) {
        fail("checkerboard: targetRows and targetCols (inner corners) must be >= 2 (got " + std::to_string(rows) +
             "x" + std::to_string(cols) + ")");
      }
      if (rows > kMaxCheckerboardSide || cols > kMaxCheckerboardSide) {
        fail("checkerboard: targetRows and targetCols must be <= " + std::to_string(kMaxCheckerboardSide));
      }
      if (!(row_spacing > 0.0) || !std::isfinite(row_spacing) || !(col_spacing > 0.0) || !std::isfinite(col_spacing)) {
        fail("checkerboard: rowSpacingMeters and colSpacingMeters must be positive lengths (m)");
      }
      return;
  }
  fail("target: unknown type " + std::to_string(static_cast<int>(type)));
}

int Target::num_points() const {
  return type == VIC_TARGET_APRILGRID ? 4 * rows * cols : rows * cols;
}

Eigen::Vector3d Target::point(int id) const {
  if (!valid_id(id)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT,
                "target: point id " + std::to_string(id) + " out of range [0, " + std::to_string(num_points()) + ")");
  }
  if (type == VIC_TARGET_APRILGRID) {
    // Kalibr: a (2 tagRows) x (2 tagCols) corner grid, id = r * 2 tagCols + c.
    const int point_cols = 2 * cols;
    const int r = id / point_cols, c = id % point_cols;
    const double pitch = (1.0 + tag_spacing) * tag_size;
    return Eigen::Vector3d((c / 2) * pitch + (c % 2) * tag_size, (r / 2) * pitch + (r % 2) * tag_size, 0.0);
  }
  const int r = id / cols, c = id % cols;
  return Eigen::Vector3d(c * col_spacing, r * row_spacing, 0.0);
}

std::array<int, 4> Target::tag_corner_ids(int tag) const {
  if (type != VIC_TARGET_APRILGRID || tag < 0 || tag >= num_tags()) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "target: tag " + std::to_string(tag) + " is not on this target");
  }
  const int point_cols = 2 * cols;
  const int b = 2 * (tag / cols) * point_cols + 2 * (tag % cols);
  return {b, b + 1, b + point_cols + 1, b + point_cols};  // lower-left, lower-right, upper-right, upper-left
}

}  // namespace vic
