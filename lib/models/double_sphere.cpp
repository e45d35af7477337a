#include "models/double_sphere.hpp"

#include <cmath>

#include "common/error.hpp"

namespace vic {

DoubleSphereCamera::DoubleSphereCamera(const Eigen::VectorXd& params, int width, int height)
    : CameraModel(params, width, height) {
  if (params.size() != 6) {
    throw Error(VIC_ERROR_BAD_INPUT,
                "camera ds: expected 6 parameters (xi alpha fu fv cu cv), got " + std::to_string(params.size()));
  }
  init();
}

void DoubleSphereCamera::validate(const Eigen::VectorXd& params) const {
  if (!(params[0] > -1.0 && params[0] <= 1.0)) throw Error(VIC_ERROR_BAD_INPUT, "camera ds: xi must lie in (-1, 1]");
  if (!(params[1] >= 0.0 && params[1] <= 1.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera ds: alpha must lie in [0, 1]");
  }
  if (!(params[2] > 0.0) || !(params[3] > 0.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera ds: focal lengths fu, fv must be positive");
  }
}

void DoubleSphereCamera::params_changed() {
  const double xi = params_[0], alpha = params_[1];
  const double w1 = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
  w2_ = (w1 + xi) / std::sqrt(2.0 * w1 * xi + xi * xi + 1.0);  // Usenko 2018 eq. 44
}

bool DoubleSphereCamera::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC,
                                 Matrix2Xd* d_uv_d_params) const {
  const double xi = params_[0], alpha = params_[1], fu = params_[2], fv = params_[3];
  const double X = p_C.x(), Y = p_C.y(), Z = p_C.z();
  const double d1 = p_C.norm();
  if (!(Z > -w2_ * d1)) return false;  // Usenko 2018 eq. 43
  const double zeta = xi * d1 + Z;
  const double d2 = std::sqrt(X * X + Y * Y + zeta * zeta);
  const double den = alpha * d2 + (1.0 - alpha) * zeta;
  if (!(den > 0.0)) return false;
  const double inv_den = 1.0 / den;
  const double mx = X * inv_den, my = Y * inv_den;
  *uv << fu * mx + params_[4], fv * my + params_[5];
  if (d_uv_d_pC) {
    const Eigen::RowVector3d d_zeta_d_p = (xi / d1) * p_C.transpose() + Eigen::RowVector3d(0.0, 0.0, 1.0);
    const Eigen::RowVector3d d_d2_d_p = (Eigen::RowVector3d(X, Y, 0.0) + zeta * d_zeta_d_p) / d2;
    const Eigen::RowVector3d d_den_d_p = alpha * d_d2_d_p + (1.0 - alpha) * d_zeta_d_p;
    Matrix23d d_m_d_p = -Eigen::Vector2d(mx, my) * d_den_d_p * inv_den;
    d_m_d_p(0, 0) += inv_den;
    d_m_d_p(1, 1) += inv_den;
    *d_uv_d_pC = Eigen::Vector2d(fu, fv).asDiagonal() * d_m_d_p;
  }
  if (d_uv_d_params) {
    if (d_uv_d_params->cols() != num_params()) d_uv_d_params->resize(2, num_params());
    auto& J = *d_uv_d_params;
    const double d_den_d_xi = (alpha * zeta / d2 + (1.0 - alpha)) * d1;
    const double d_den_d_alpha = d2 - zeta;
    J.col(0) << -fu * mx * inv_den * d_den_d_xi, -fv * my * inv_den * d_den_d_xi;
    J.col(1) << -fu * mx * inv_den * d_den_d_alpha, -fv * my * inv_den * d_den_d_alpha;
    J.rightCols<4>() << mx, 0.0, 1.0, 0.0,  //
        0.0, my, 0.0, 1.0;
  }
  return true;
}

bool DoubleSphereCamera::unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const {
  const double xi = params_[0], alpha = params_[1];
  const double mx = (uv.x() - params_[4]) / params_[2], my = (uv.y() - params_[5]) / params_[3];
  const double r2 = mx * mx + my * my;
  const double s = 1.0 - (2.0 * alpha - 1.0) * r2;
  if (!(s >= 0.0)) return false;  // Usenko 2018 eq. 47: r2 <= 1 / (2 alpha - 1) when alpha > 1/2
  const double mz = (1.0 - alpha * alpha * r2) / (alpha * std::sqrt(s) + 1.0 - alpha);
  const double disc = mz * mz + (1.0 - xi * xi) * r2;
  if (!(disc >= 0.0)) return false;
  const double k = (mz * xi + std::sqrt(disc)) / (mz * mz + r2);
  const Eigen::Vector3d p(k * mx, k * my, k * mz - xi);
  if (!(p.z() > -w2_ * p.norm())) return false;
  *bearing_C = p.normalized();
  return true;
}

}  // namespace vic
