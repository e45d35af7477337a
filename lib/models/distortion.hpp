// Lens distortion on normalised image coordinates m = (x, y), as Kalibr and OpenCV define it.
//
// radtan (Kalibr RadialTangentialDistortion, OpenCV k1 k2 p1 p2), coefficients [k1 k2 p1 p2]:
//   r2 = x^2 + y^2,  radial = 1 + k1 r2 + k2 r2^2
//   x_d = x radial + 2 p1 x y + p2 (r2 + 2 x^2)
//   y_d = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
//   Domain: r2 < r2_max, the first r2 > 0 where d(r radial)/dr = 1 + 3 k1 r2 + 5 k2 r2^2 vanishes
//   (infinite if it never does): beyond it the radial map folds back and has no unique inverse.
//
// equidistant (Kalibr EquidistantDistortion, OpenCV fisheye), coefficients [k1 k2 k3 k4]:
//   r = |m|,  theta = atan(r),  theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
//   m_d = (theta_d / r) m        (m_d = m at r = 0)
//   Domain: theta < theta_max, the first theta in (0, pi/2) where d theta_d / d theta vanishes
//   (pi/2 if none): the map from theta to theta_d is increasing there, so it is invertible.
//
// none: m_d = m, every m is in the domain.
//
// distort() returns false outside the domain; undistort() inverts it (Gauss-Newton for radtan,
// Newton on theta for equidistant) and returns false if the inverse leaves the domain or does not
// converge. Neither allocates.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace vic {

class Distortion {
 public:
  enum class Type { kNone, kRadTan, kEquidistant };
  static constexpr int kMaxCoeffs = 4;
  using Matrix24d = Eigen::Matrix<double, 2, kMaxCoeffs>;

  Distortion() = default;
  // coeffs: num_coeffs(type) values (ignored for kNone).
  Distortion(Type type, const double* coeffs);

  static int num_coeffs(Type type) { return type == Type::kNone ? 0 : 4; }
  Type type() const { return type_; }
  int num_coeffs() const { return num_coeffs(type_); }

  // d_md_d_m (2x2) and d_md_d_coeffs (the first num_coeffs() columns are set) are optional.
  bool distort(const Eigen::Vector2d& m, Eigen::Vector2d* m_d, Eigen::Matrix2d* d_md_d_m = nullptr,
               Matrix24d* d_md_d_coeffs = nullptr) const;
  bool undistort(const Eigen::Vector2d& m_d, Eigen::Vector2d* m) const;

  // The domain's bound: r2_max for radtan, theta_max for equidistant (infinity for none / unbounded).
  double domain_limit() const { return limit_; }

 private:
  bool in_domain(const Eigen::Vector2d& m) const;

  Type type_ = Type::kNone;
  double k_[kMaxCoeffs] = {0.0, 0.0, 0.0, 0.0};
  double limit_ = std::numeric_limits<double>::infinity();
};

}  // namespace vic
