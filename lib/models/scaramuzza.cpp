#include "models/scaramuzza.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "math/roots.hpp"

namespace vic {
namespace {
constexpr int kFirstCoeff = 5;  // params_: s_x s_theta s_y x0 y0 a_0 ... a_n
}  // namespace

ScaramuzzaCamera::ScaramuzzaCamera(const Eigen::VectorXd& params, int width, int height)
    : CameraModel(params, width, height) {
  if (params.size() < kFirstCoeff + 2) {
    throw Error(VIC_ERROR_BAD_INPUT,
                "camera scaramuzza: expected s_x s_theta s_y x0 y0 and at least 2 polynomial coefficients, got " +
                    std::to_string(params.size()) + " parameters");
  }
  init();
}

void ScaramuzzaCamera::validate(const Eigen::VectorXd& params) const {
  if (!(params[0] > 0.0) || !(params[2] > 0.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera scaramuzza: pixel scales s_x, s_y must be positive");
  }
  if (!(params[kFirstCoeff] > 0.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera scaramuzza: a_0 = f(0) must be positive (Z > 0 in front of the lens)");
  }
}

double ScaramuzzaCamera::poly(double rho) const {
  double f = 0.0;
  for (Eigen::Index i = params_.size() - 1; i >= kFirstCoeff; --i) f = f * rho + params_[i];
  return f;
}

double ScaramuzzaCamera::poly_derivative(double rho) const {
  double df = 0.0;
  for (Eigen::Index i = params_.size() - 1; i > kFirstCoeff; --i) {
    df = df * rho + static_cast<double>(i - kFirstCoeff) * params_[i];
  }
  return df;
}

Eigen::Vector2d ScaramuzzaCamera::analog_from_pixel(const Eigen::Vector2d& xy) const {
  const double v = (xy.y() - params_[4]) / params_[2];
  const double u = (xy.x() - params_[3] - params_[1] * v) / params_[0];
  return Eigen::Vector2d(u, v);
}

void ScaramuzzaCamera::params_changed() {
  double rho_image = 0.0;
  for (const double x : {-0.5, width_ - 0.5}) {
    for (const double y : {-0.5, height_ - 0.5}) {
      rho_image = std::max(rho_image, analog_from_pixel(Eigen::Vector2d(x, y)).norm());
    }
  }
  // f(rho) / rho decreases while f(rho) - rho f'(rho) > 0 (it equals a_0 > 0 at rho = 0).
  rho_max_ = first_nonpositive([this](double rho) { return poly(rho) - rho * poly_derivative(rho); }, 0.0,
                               rho_image);
  f_rho_max_ = poly(rho_max_);
}

bool ScaramuzzaCamera::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC,
                               Matrix2Xd* d_uv_d_params) const {
  const double X = p_C.x(), Y = p_C.y(), Z = p_C.z();
  const double r = std::sqrt(X * X + Y * Y);
  // eq. 11b times r: g(beta) = r f(beta) - Z beta, g(0) = r a_0 >= 0; one root in (0, rho_max) iff
  // g(rho_max) < 0 (on the axis: Z > 0).
  const double g_rho_max = r * f_rho_max_ - Z * rho_max_;
  if (!(g_rho_max < 0.0)) return false;
  double beta = 0.0;
  double s;  // beta / r, the scale of eq. 11a
  if (r > 0.0) {
    const auto g = [this, r, Z](double b, double* value, double* slope) {
      *value = r * poly(b) - Z * b;
      *slope = r * poly_derivative(b) - Z;
    };
    const double guess = Z > 0.0 ? params_[kFirstCoeff] * r / Z : 0.5 * rho_max_;  // the pinhole f = a_0
    if (!bracketed_newton(g, 0.0, r * params_[kFirstCoeff], rho_max_, g_rho_max, guess, &beta)) return false;
    s = beta / r;
  } else {
    s = params_[kFirstCoeff] / Z;  // the limit of beta / r: f(0) = Z s
  }
  const double u = s * X, v = s * Y;
  const double s_x = params_[0], s_theta = params_[1], s_y = params_[2];
  *uv << s_x * u + s_theta * v + params_[3], s_y * v + params_[4];  // eq. 13
  if (!d_uv_d_pC && !d_uv_d_params) return true;

  const double df = poly_derivative(beta);
  const double gamma = Z - r * df;  // eq. 12b
  if (!(gamma > 0.0)) return false;
  Eigen::Matrix2d A;  // eq. 13's affine map
  A << s_x, s_theta, 0.0, s_y;
  if (d_uv_d_pC) {
    // eq. 12a with beta = s r and Z - gamma = r f'(beta):
    //   d(u, v)/dp = s [I 0] + (s / gamma) (X, Y)^T (f'(beta) X / r, f'(beta) Y / r, -1),
    // which stays finite as r -> 0.
    const double k_x = r > 0.0 ? df * X / r : 0.0;
    const double k_y = r > 0.0 ? df * Y / r : 0.0;
    Matrix23d d_analog_d_p = (s / gamma) * Eigen::Vector2d(X, Y) * Eigen::RowVector3d(k_x, k_y, -1.0);
    d_analog_d_p(0, 0) += s;
    d_analog_d_p(1, 1) += s;
    *d_uv_d_pC = A * d_analog_d_p;
  }
  if (d_uv_d_params) {
    if (d_uv_d_params->cols() != num_params()) d_uv_d_params->resize(2, num_params());
    auto& J = *d_uv_d_params;
    J.leftCols<5>() << u, v, 0.0, 1.0, 0.0,  //
        0.0, 0.0, v, 0.0, 1.0;
    // d beta / d a_i = r beta^i / gamma (implicit function of eq. 11b), so d(u, v)/d a_i = (X, Y) beta^i / gamma.
    const Eigen::Vector2d d_xy_d_a0 = A * Eigen::Vector2d(X, Y) / gamma;
    double beta_pow = 1.0;
    for (Eigen::Index i = kFirstCoeff; i < params_.size(); ++i) {
      J.col(i) = beta_pow * d_xy_d_a0;
      beta_pow *= beta;
    }
  }
  return true;
}

bool ScaramuzzaCamera::unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const {
  const Eigen::Vector2d analog = analog_from_pixel(uv);
  const double rho = analog.norm();
  if (!(rho < rho_max_)) return false;
  *bearing_C = Eigen::Vector3d(analog.x(), analog.y(), poly(rho)).normalized();  // eq. 10a
  return true;
}

}  // namespace vic
