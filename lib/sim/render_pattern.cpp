#include "sim/render_pattern.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <new>

#include "common/error.hpp"

namespace vic {
namespace {

// Sorted, de-duplicated boundaries within [lo, hi] (both included).
std::vector<double> clean_bounds(std::vector<double> b, double lo, double hi) {
  b.push_back(lo);
  b.push_back(hi);
  std::sort(b.begin(), b.end());
  std::vector<double> out;
  for (double v : b) {
    if (v < lo || v > hi) continue;
    if (out.empty() || v - out.back() > 1e-12) out.push_back(v);
  }
  return out;
}

}  // namespace

TargetPattern::TargetPattern(const Target& target, double margin_m) : target_(target) {
  target_.validate();
  std::vector<double> xb, yb;
  if (target_.type == VIC_TARGET_APRILGRID) {
    const double S = target_.tag_size, s = target_.tag_spacing * S, pitch = S + s;
    const double margin = margin_m < 0.0 ? S : margin_m;
    paper_x0_ = -s - margin;
    paper_y0_ = -s - margin;
    paper_x1_ = target_.cols * pitch + margin;
    paper_y1_ = target_.rows * pitch + margin;

    std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(),
                                                                          tag36h11_destroy);
    if (!family) throw std::bad_alloc();
    if (static_cast<uint32_t>(target_.num_tags()) > family->ncodes) {
      throw Error(VIC_ERROR_BAD_INPUT, "the AprilGrid has " + std::to_string(target_.num_tags()) +
                                           " tags; tag36h11 has " +
                                           std::to_string(family->ncodes) + " codes");
    }
    // libapriltag's tag36h11: a 1-cell border ring, data cells 1..6; code bits MSB first, 1 white.
    tag_white_.assign(static_cast<size_t>(target_.num_tags()) * 36, 0);
    for (int tag = 0; tag < target_.num_tags(); ++tag) {
      const uint64_t code = family->codes[tag];
      for (uint32_t k = 0; k < family->nbits; ++k) {
        const uint32_t cx = family->bit_x[k] - 1, cy = family->bit_y[k] - 1;
        tag_white_[static_cast<size_t>(tag) * 36 + cy * 6 + cx] =
            static_cast<uint8_t>((code >> (family->nbits - 1 - k)) & 1u);
      }
    }
    const int n = 6 + 2 * target_.border_bits;
    for (int k = 0; k <= target_.cols; ++k) {
      xb.push_back(k * pitch - s);
      xb.push_back(k * pitch);
      for (int c = 1; k < target_.cols && c <= n; ++c) xb.push_back(k * pitch + c * S / n);
    }
    for (int k = 0; k <= target_.rows; ++k) {
      yb.push_back(k * pitch - s);
      yb.push_back(k * pitch);
      for (int c = 1; k < target_.rows && c <= n; ++c) yb.push_back(k * pitch + c * S / n);
    }
  } else {
    const double cs = target_.col_spacing, rs = target_.row_spacing;
    const double margin_x = margin_m < 0.0 ? cs : margin_m;
    const double margin_y = margin_m < 0.0 ? rs : margin_m;
    paper_x0_ = -cs - margin_x;
    paper_y0_ = -rs - margin_y;
    paper_x1_ = target_.cols * cs + margin_x;
    paper_y1_ = target_.rows * rs + margin_y;
    for (int j = -1; j <= target_.cols; ++j) xb.push_back(j * cs);
    for (int i = -1; i <= target_.rows; ++i) yb.push_back(i * rs);
  }
  x_axis_.index(clean_bounds(xb, paper_x0_, paper_x1_));
  y_axis_.index(clean_bounds(yb, paper_y0_, paper_y1_));

  const size_t nx = static_cast<size_t>(x_axis_.cells()), ny = static_cast<size_t>(y_axis_.cells());
  region_albedo_.resize(nx * ny + 1);
  for (size_t iy = 0; iy < ny; ++iy) {
    const double y = 0.5 * (y_axis_.bounds[iy] + y_axis_.bounds[iy + 1]);
    for (size_t ix = 0; ix < nx; ++ix) {
      const double x = 0.5 * (x_axis_.bounds[ix] + x_axis_.bounds[ix + 1]);
      region_albedo_[iy * nx + ix] = albedo_from_geometry(x, y);
    }
  }
  region_albedo_.back() = kOffPaper;
}

void TargetPattern::Axis::index(std::vector<double> b) {
  bounds = std::move(b);
  double narrowest = bounds.back() - bounds.front();
  for (size_t i = 0; i + 1 < bounds.size(); ++i) narrowest = std::min(narrowest, bounds[i + 1] - bounds[i]);
  origin = bounds.front();
  inv_bin = 2.0 / narrowest;  // two bins per narrowest cell: a bin holds at most one boundary
  const size_t bins = static_cast<size_t>((bounds.back() - origin) * inv_bin) + 2;
  first.resize(bins);
  size_t cell = 0;
  for (size_t k = 0; k < bins; ++k) {
    const double start = origin + k / inv_bin;
    while (cell + 2 < bounds.size() && bounds[cell + 1] <= start) ++cell;
    first[k] = static_cast<int32_t>(cell);
  }
}

int32_t TargetPattern::Axis::cell(double v) const {
  const size_t bin = std::min(first.size() - 1, static_cast<size_t>((v - origin) * inv_bin));
  int32_t c = first[bin];
  while (c + 1 < cells() && bounds[static_cast<size_t>(c) + 1] <= v) ++c;
  return c;
}

int32_t TargetPattern::region(double x, double y) const {
  const int32_t off = static_cast<int32_t>(region_albedo_.size() - 1);
  if (!(x >= paper_x0_ && x < paper_x1_ && y >= paper_y0_ && y < paper_y1_)) return off;
  return y_axis_.cell(y) * x_axis_.cells() + x_axis_.cell(x);
}

float TargetPattern::albedo_from_geometry(double x, double y) const {
  if (!(x >= paper_x0_ && x < paper_x1_ && y >= paper_y0_ && y < paper_y1_)) return kOffPaper;
  const bool black = target_.type == VIC_TARGET_APRILGRID ? in_black_aprilgrid(x, y)
                                                          : in_black_checkerboard(x, y);
  return black ? 0.0f : 1.0f;
}

bool TargetPattern::in_black_aprilgrid(double x, double y) const {
  const double S = target_.tag_size, s = target_.tag_spacing * S, pitch = S + s;
  // Which pitch interval, and where in it: [k pitch, k pitch + S) is tag k, [k pitch - s, k pitch)
  // the gap before it.
  const int kx = static_cast<int>(std::floor((x + s) / pitch));
  const int ky = static_cast<int>(std::floor((y + s) / pitch));
  const double fx = x - kx * pitch, fy = y - ky * pitch;  // in [-s, S)
  const bool gap_x = fx < 0.0, gap_y = fy < 0.0;
  if (gap_x && gap_y) return kx >= 0 && kx <= target_.cols && ky >= 0 && ky <= target_.rows;
  if (gap_x || gap_y) return false;
  if (kx < 0 || kx >= target_.cols || ky < 0 || ky >= target_.rows) return false;
  const int n = 6 + 2 * target_.border_bits, b = target_.border_bits;
  const int cx = std::min(n - 1, static_cast<int>(std::floor(fx / S * n)));
  const int cy = n - 1 - std::min(n - 1, static_cast<int>(std::floor(fy / S * n)));  // row 0 at +y
  if (cx < b || cx >= n - b || cy < b || cy >= n - b) return true;  // the black ring
  const size_t tag = static_cast<size_t>(ky * target_.cols + kx);
  return tag_white_[tag * 36 + static_cast<size_t>((cy - b) * 6 + (cx - b))] == 0;
}

bool TargetPattern::in_black_checkerboard(double x, double y) const {
  const double cs = target_.col_spacing, rs = target_.row_spacing;
  const int j = static_cast<int>(std::floor(x / cs)) + 1;
  const int i = static_cast<int>(std::floor(y / rs)) + 1;
  if (i < 0 || i > target_.rows || j < 0 || j > target_.cols) return false;
  return (i + j) % 2 == 0;
}

}  // namespace vic
