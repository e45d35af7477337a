// Target geometry against values worked out by hand from Kalibr's layout (conventions.md).
#include <gtest/gtest.h>

#include <set>

#include "common/error.hpp"
#include "models/target.hpp"

namespace vic {
namespace {

// A 2 x 3 AprilGrid (tagRows 2, tagCols 3), tagSize 0.1 m, tagSpacing 0.3: the corner grid has
// 4 rows x 6 columns; a tag and its gap span 0.13 m, so the corner columns sit at
// x = 0, 0.10, 0.13, 0.23, 0.26, 0.36 and the rows at y = 0, 0.10, 0.13, 0.23.
TEST(Target, AprilGridPointPositions) {
  const Target t = Target::aprilgrid(2, 3, 0.1, 0.3);
  t.validate();
  ASSERT_EQ(t.num_points(), 24);
  ASSERT_EQ(t.num_tags(), 6);
  const double xs[6] = {0.0, 0.10, 0.13, 0.23, 0.26, 0.36};
  const double ys[4] = {0.0, 0.10, 0.13, 0.23};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 6; ++c) {
      const Eigen::Vector3d p = t.point(r * 6 + c);
      EXPECT_NEAR(p.x(), xs[c], 1e-15) << "id " << r * 6 + c;
      EXPECT_NEAR(p.y(), ys[r], 1e-15) << "id " << r * 6 + c;
      EXPECT_EQ(p.z(), 0.0);
    }
  }
  // A few ids spelled out.
  EXPECT_TRUE(t.point(0).isApprox(Eigen::Vector3d(0.0, 0.0, 0.0)));
  EXPECT_NEAR((t.point(9) - Eigen::Vector3d(0.23, 0.10, 0.0)).norm(), 0.0, 1e-15);   // r 1, c 3
  EXPECT_NEAR((t.point(23) - Eigen::Vector3d(0.36, 0.23, 0.0)).norm(), 0.0, 1e-15);  // r 3, c 5
}

TEST(Target, AprilGridTagCorners) {
  const Target t = Target::aprilgrid(2, 3, 0.1, 0.3);
  // Lower-left, lower-right, upper-right, upper-left; tag i at tag-row i / 3, tag-column i % 3.
  const std::array<int, 4> expected[6] = {{0, 1, 7, 6},     {2, 3, 9, 8},     {4, 5, 11, 10},
                                          {12, 13, 19, 18}, {14, 15, 21, 20}, {16, 17, 23, 22}};
  std::set<int> all;
  for (int tag = 0; tag < 6; ++tag) {
    const std::array<int, 4> ids = t.tag_corner_ids(tag);
    EXPECT_EQ(ids, expected[tag]) << "tag " << tag;
    all.insert(ids.begin(), ids.end());
    // The corners span one tag: tagSize wide and high, counter-clockwise from lower-left.
    const Eigen::Vector3d ll = t.point(ids[0]), lr = t.point(ids[1]), ur = t.point(ids[2]), ul = t.point(ids[3]);
    EXPECT_NEAR((lr - ll - Eigen::Vector3d(0.1, 0, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((ur - ll - Eigen::Vector3d(0.1, 0.1, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((ul - ll - Eigen::Vector3d(0, 0.1, 0)).norm(), 0.0, 1e-15);
  }
  EXPECT_EQ(all.size(), 24u);  // every point belongs to exactly one tag
  // Tag 4 (tag-row 1, tag-column 1) starts at (0.13, 0.13).
  EXPECT_NEAR((t.point(t.tag_corner_ids(4)[0]) - Eigen::Vector3d(0.13, 0.13, 0)).norm(), 0.0, 1e-15);
}

TEST(Target, EurocGridLastPoint) {
  // 6 x 6 tags of 0.088 m, spacing 0.3: the last corner (id 143) at 5 * 1.3 * 0.088 + 0.088 = 0.66 m.
  const Target t = Target::aprilgrid(6, 6, 0.088, 0.3);
  ASSERT_EQ(t.num_points(), 144);
  EXPECT_NEAR(t.point(143).x(), 0.66, 1e-15);
  EXPECT_NEAR(t.point(143).y(), 0.66, 1e-15);
  EXPECT_EQ(t.tag_corner_ids(35), (std::array<int, 4>{130, 131, 143, 142}));
}

TEST(Target, CheckerboardPoints) {
  const Target t = Target::checkerboard(3, 4, 0.02, 0.03);
  t.validate();
  ASSERT_EQ(t.num_points(), 12);
  EXPECT_EQ(t.num_tags(), 0);
  EXPECT_NEAR((t.point(0) - Eigen::Vector3d(0, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t.point(3) - Eigen::Vector3d(0.09, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t.point(7) - Eigen::Vector3d(0.09, 0.02, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t.point(11) - Eigen::Vector3d(0.09, 0.04, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t.point(4) - Eigen::Vector3d(0, 0.02, 0)).norm(), 0.0, 1e-15);
}

vic_status validate_status(const Target& t) {
  try {
    t.validate();
  } catch (const Error& e) {
    EXPECT_FALSE(std::string(e.what()).empty());
    return e.status();
  }
  return VIC_OK;
}

TEST(Target, ValidateRejectsImpossibleGeometry) {
  EXPECT_EQ(validate_status(Target::aprilgrid(6, 6, 0.088, 0.3)), VIC_OK);
  EXPECT_EQ(validate_status(Target::aprilgrid(6, 6, 0.088, 0.3, 1)), VIC_OK);
  EXPECT_EQ(validate_status(Target::aprilgrid(0, 6, 0.088, 0.3)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::aprilgrid(6, -1, 0.088, 0.3)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::aprilgrid(25, 25, 0.088, 0.3)), VIC_ERROR_BAD_INPUT);  // > 587 tags
  EXPECT_EQ(validate_status(Target::aprilgrid(6, 6, 0.0, 0.3)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::aprilgrid(6, 6, std::nan(""), 0.3)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::aprilgrid(6, 6, 0.088, 0.0)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::aprilgrid(6, 6, 0.088, 0.3, 3)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::checkerboard(7, 6, 0.028, 0.028)), VIC_OK);
  EXPECT_EQ(validate_status(Target::checkerboard(1, 6, 0.028, 0.028)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::checkerboard(7, 6, -0.028, 0.028)), VIC_ERROR_BAD_INPUT);
  EXPECT_EQ(validate_status(Target::checkerboard(7, 6, 0.028, 0.0)), VIC_ERROR_BAD_INPUT);
}

TEST(Target, OutOfRangeIdsAreRejected) {
  const Target grid = Target::aprilgrid(2, 3, 0.1, 0.3);
  EXPECT_FALSE(grid.valid_id(-1));
  EXPECT_FALSE(grid.valid_id(24));
  EXPECT_TRUE(grid.valid_id(23));
  EXPECT_THROW(grid.point(24), Error);
  EXPECT_THROW(grid.tag_corner_ids(6), Error);
  EXPECT_THROW(Target::checkerboard(3, 4, 0.02, 0.03).tag_corner_ids(0), Error);
}

}  // namespace
}  // namespace vic
