// AprilTag 3 tag36h11 with the black border Kalibr prints (conventions "Dataset folder").
//
// libapriltag describes a family by its codes and the cell of each code bit: the tag is
// width_at_border cells wide up to the outer edge of its black border, cell (0, 0) at the top-left,
// and quad_decode samples cell (x, y) at tag coordinate 2 ((x + 0.5) / width_at_border) - 1. Its
// tag36h11 has a 1-bit border: width_at_border 8, data cells 1..6. Kalibr's AprilGrid prints the same
// codes inside a 2-bit border (Kalibr issue #707): the 2-bit variant keeps the codes and moves every
// data cell by one (cells 2..7) in a tag 10 cells wide (total_width 12 with the white ring).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <apriltag/apriltag.h>

namespace vic {

class TagFamily {
 public:
  // border_bits 1 or 2; throws vic::Error(VIC_ERROR_BAD_INPUT) for any other value.
  explicit TagFamily(int border_bits);
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

  // The family to give to ONE apriltag detector (libapriltag keeps its decode table in it). The
  // detector must be destroyed before this object.
  apriltag_family_t* family() { return border_bits_ == 1 ? base_.get() : &wide_; }
  int border_bits() const { return border_bits_; }
  // Cells across the black square: 6 data cells + 2 border_bits.
  int cells_across() const { return 6 + 2 * border_bits_; }

 private:
  int border_bits_;
  // tag36h11_create(), owning the codes; destroyed by tag36h11_destroy.
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> base_;
  apriltag_family_t wide_{}; // the 2-bit variant: base_'s codes, our cell arrays and name
  std::vector<uint32_t> bit_x_, bit_y_;
  std::string name_;
};

}  // namespace vic
