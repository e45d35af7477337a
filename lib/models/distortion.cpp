#include "models/distortion.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "math/roots.hpp"

namespace vic {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHalfPi = 1.5707963267948966;

// The first r2 > 0 where 1 + 3 k1 r2 + 5 k2 r2^2 = d(r (1 + k1 r2 + k2 r2^2)) / dr vanishes.
double radtan_r2_max(double k1, double k2) {
  const double a = 5.0 * k2, b = 3.0 * k1;  // a t^2 + b t + 1
  if (a == 0.0) return b < 0.0 ? -1.0 / b : kInf;
  const double disc = b * b - 4.0 * a;
  if (disc < 0.0) return kInf;  // positive everywhere (its value at 0 is 1)
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double best = kInf;
  for (const double t : {q / a, q != 0.0 ? 1.0 / q : kInf}) {
    if (t > 0.0 && t < best) best = t;
  }
  return best;
}

// d theta_d / d theta = 1 + 3 k1 t + 5 k2 t^2 + 7 k3 t^3 + 9 k4 t^4 with t = theta^2.
double equidistant_slope(const double* k, double theta) {
  const double t = theta * theta;
  return 1.0 + t * (3.0 * k[0] + t * (5.0 * k[1] + t * (7.0 * k[2] + t * 9.0 * k[3])));
}

// theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8).
double equidistant_theta_d(const double* k, double theta) {
  const double t = theta * theta;
  return theta * (1.0 + t * (k[0] + t * (k[1] + t * (k[2] + t * k[3]))));
}

}  // namespace

Distortion::Distortion(Type type, const double* coeffs) : type_(type) {
  for (int i = 0; i < num_coeffs(type); ++i) k_[i] = coeffs[i];
  switch (type_) {
    case Type::kNone:
      limit_ = kInf;
      break;
    case Type::kRadTan:
      limit_ = radtan_r2_max(k_[0], k_[1]);
      break;
    case Type::kEquidistant:
      limit_ = first_nonpositive([this](double theta) { return equidistant_slope(k_, theta); }, 0.0, kHalfPi);
      break;
  }
}

bool Distortion::in_domain(const Eigen::Vector2d& m) const {
  switch (type_) {
    case Type::kNone:
      return true;
    case Type::kRadTan:
      return m.squaredNorm() < limit_;
    case Type::kEquidistant:
      return std::atan(m.norm()) < limit_;
  }
  return false;
}

bool Distortion::distort(const Eigen::Vector2d& m, Eigen::Vector2d* m_d, Eigen::Matrix2d* d_md_d_m,
                         Matrix24d* d_md_d_coeffs) const {
  const double x = m.x(), y = m.y();
  switch (type_) {
    case Type::kNone: {
      *m_d = m;
      if (d_md_d_m) d_md_d_m->setIdentity();
      return true;
    }
    case Type::kRadTan: {
      const double k1 = k_[0], k2 = k_[1], p1 = k_[2], p2 = k_[3];
      const double r2 = x * x + y * y;
      if (!(r2 < limit_)) return false;
      const double radial = 1.0 + r2 * (k1 + k2 * r2);
      *m_d << x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
      if (d_md_d_m) {
        const double dradial_dr2 = k1 + 2.0 * k2 * r2;  // d radial / d x = 2 x dradial_dr2
        (*d_md_d_m)(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
        (*d_md_d_m)(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
        (*d_md_d_m)(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
        (*d_md_d_m)(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
      }
      if (d_md_d_coeffs) {
        *d_md_d_coeffs << x * r2, x * r2 * r2, 2.0 * x * y, r2 + 2.0 * x * x,  //
            y * r2, y * r2 * r2, r2 + 2.0 * y * y, 2.0 * x * y;
      }
      return std::isfinite(m_d->x()) && std::isfinite(m_d->y());
    }
    case Type::kEquidistant: {
      const double r2 = x * x + y * y;
      const double r = std::sqrt(r2);
      const double theta = std::atan(r);
      if (!(theta < limit_)) return false;
      const double theta_d = equidistant_theta_d(k_, theta);
      // s = theta_d / r and (ds/dr) / r; their series s = 1 + (k1 - 1/3) r^2 near the axis.
      double s, ds_dr_over_r, theta_over_r;
      if (r < 1e-6) {
        s = 1.0 + (k_[0] - 1.0 / 3.0) * r2;
        ds_dr_over_r = 2.0 * (k_[0] - 1.0 / 3.0);
        theta_over_r = 1.0 - r2 / 3.0;
      } else {
        s = theta_d / r;
        const double dtheta_d_dr = equidistant_slope(k_, theta) / (1.0 + r2);
        ds_dr_over_r = (dtheta_d_dr * r - theta_d) / (r2 * r);
        theta_over_r = theta / r;
      }
      *m_d = s * m;
      if (d_md_d_m) *d_md_d_m = s * Eigen::Matrix2d::Identity() + ds_dr_over_r * m * m.transpose();
      if (d_md_d_coeffs) {
        // d m_d / d k_j = theta^(2j+1) m / r, j = 1..4.
        const double t = theta * theta;
        double theta_pow = theta_over_r * t;
        for (int j = 0; j < 4; ++j) {
          d_md_d_coeffs->col(j) = theta_pow * m;
          theta_pow *= t;
        }
      }
      return true;
    }
  }
  return false;
}

bool Distortion::undistort(const Eigen::Vector2d& m_d, Eigen::Vector2d* m) const {
  switch (type_) {
    case Type::kNone:
      *m = m_d;
      return true;
    case Type::kRadTan: {
      // Gauss-Newton (Newton: the system is square) from m = m_d, with step halving to keep the
      // residual decreasing and the iterate inside the domain.
      Eigen::Vector2d x = m_d, m_d_x;
      Eigen::Matrix2d J;
      if (!distort(x, &m_d_x, &J)) {
        x.setZero();
        distort(x, &m_d_x, &J);
      }
      Eigen::Vector2d e = m_d_x - m_d;
      const double tol = 1e-15 * (1.0 + m_d.norm());
      for (int iter = 0; iter < 50 && e.norm() > tol; ++iter) {
        const Eigen::Vector2d dx = J.partialPivLu().solve(e);
        double t = 1.0;
        bool improved = false;
        for (int halving = 0; halving < 30; ++halving, t *= 0.5) {
          const Eigen::Vector2d x_new = x - t * dx;
          Eigen::Vector2d m_new;
          Eigen::Matrix2d J_new;
          if (distort(x_new, &m_new, &J_new) && (m_new - m_d).norm() < e.norm()) {
            x = x_new;
            J = J_new;
            e = m_new - m_d;
            improved = true;
            break;
          }
        }
        if (!improved) break;
      }
      *m = x;
      return e.norm() <= 1e-12 * (1.0 + m_d.norm());
    }
    case Type::kEquidistant: {
      const double theta_d = m_d.norm();
      if (theta_d == 0.0) {
        m->setZero();
        return true;
      }
      // theta_d(theta) increases on [0, limit_): solve theta_d(theta) = |m_d| there.
      double theta;
      const auto fdf = [this, theta_d](double th, double* f, double* df) {
        *f = equidistant_theta_d(k_, th) - theta_d;
        *df = equidistant_slope(k_, th);
      };
      if (!bracketed_newton(fdf, 0.0, limit_, theta_d, &theta) || !(theta < limit_)) return false;
      *m = (std::tan(theta) / theta_d) * m_d;
      return std::isfinite(m->x()) && std::isfinite(m->y());
    }
  }
  return false;
}

}  // namespace vic
