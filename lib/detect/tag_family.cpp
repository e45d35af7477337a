#include "detect/tag_family.hpp"

#include <apriltag/tag36h11.h>

#include <new>

#include "common/error.hpp"

namespace vic {

TagFamily::TagFamily(int border_bits) : border_bits_(border_bits), base_(nullptr, tag36h11_destroy) {
  if (border_bits != 1 && border_bits != 2) {
    throw Error(VIC_ERROR_BAD_INPUT,
                "tagBorderBits is " + std::to_string(border_bits) + " (must be 1 or 2)");
  }
  base_.reset(tag36h11_create());
  if (base_ == nullptr) throw std::bad_alloc();
  if (border_bits_ == 1) return;
  const int shift = border_bits_ - 1;  // extra border cells on each side
  bit_x_.assign(base_->bit_x, base_->bit_x + base_->nbits);
  bit_y_.assign(base_->bit_y, base_->bit_y + base_->nbits);
  for (uint32_t& x : bit_x_) x += shift;
  for (uint32_t& y : bit_y_) y += shift;
  name_ = "tag36h11_border2";
  wide_.ncodes = base_->ncodes;
  wide_.codes = base_->codes;
  wide_.width_at_border = base_->width_at_border + 2 * shift;
  wide_.total_width = base_->total_width + 2 * shift;
  wide_.reversed_border = base_->reversed_border;
  wide_.nbits = base_->nbits;
  wide_.bit_x = bit_x_.data();
  wide_.bit_y = bit_y_.data();
  wide_.h = base_->h;
  wide_.name = name_.data();
  wide_.impl = nullptr;
}

}  // namespace vic
