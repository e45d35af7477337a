#include "models/eucm.hpp"

#include <cmath>

#include "common/error.hpp"

namespace vic {

EucmCamera::EucmCamera(const Eigen::VectorXd& params, int width, int height)
    : CameraModel(params, width, height) {
  if (params.size() != 6) {
    throw Error(VIC_ERROR_BAD_INPUT,
                "camera eucm: expected 6 parameters (alpha beta fu fv cu cv), got " + std::to_string(params.size()));
  }
  init();
}

void EucmCamera::validate(const Eigen::VectorXd& params) const {
  if (!(params[0] >= 0.0 && params[0] <= 1.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera eucm: alpha must lie in [0, 1]");
  }
  if (!(params[1] > 0.0)) throw Error(VIC_ERROR_BAD_INPUT, "camera eucm: beta must be positive");
  if (!(params[2] > 0.0) || !(params[3] > 0.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera eucm: focal lengths fu, fv must be positive");
  }
}

void EucmCamera::params_changed() {
  const double alpha = params_[0];
  w_ = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
}

bool EucmCamera::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC,
                         Matrix2Xd* d_uv_d_params) const {
  const double alpha = params_[0], beta = params_[1], fu = params_[2], fv = params_[3];
  const double X = p_C.x(), Y = p_C.y(), Z = p_C.z();
  const double r2 = X * X + Y * Y;
  const double rho = std::sqrt(beta * r2 + Z * Z);
  if (!(Z > -w_ * rho)) return false;
  const double den = alpha * rho + (1.0 - alpha) * Z;
  if (!(den > 0.0)) return false;
  const double inv_den = 1.0 / den;
  const double mx = X * inv_den, my = Y * inv_den;
  *uv << fu * mx + params_[4], fv * my + params_[5];
  if (d_uv_d_pC) {
    const Eigen::RowVector3d d_den_d_p =
        (alpha / rho) * Eigen::RowVector3d(beta * X, beta * Y, Z) + Eigen::RowVector3d(0.0, 0.0, 1.0 - alpha);
    Matrix23d d_m_d_p = -Eigen::Vector2d(mx, my) * d_den_d_p * inv_den;
    d_m_d_p(0, 0) += inv_den;
    d_m_d_p(1, 1) += inv_den;
    *d_uv_d_pC = Eigen::Vector2d(fu, fv).asDiagonal() * d_m_d_p;
  }
  if (d_uv_d_params) {
    if (d_uv_d_params->cols() != num_params()) d_uv_d_params->resize(2, num_params());
    auto& J = *d_uv_d_params;
    const double d_den_d_alpha = rho - Z;
    const double d_den_d_beta = alpha * r2 / (2.0 * rho);
    J.col(0) << -fu * mx * inv_den * d_den_d_alpha, -fv * my * inv_den * d_den_d_alpha;
    J.col(1) << -fu * mx * inv_den * d_den_d_beta, -fv * my * inv_den * d_den_d_beta;
    J.rightCols<4>() << mx, 0.0, 1.0, 0.0,  //
        0.0, my, 0.0, 1.0;
  }
  return true;
}

bool EucmCamera::unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const {
  const double alpha = params_[0], beta = params_[1];
  const double mx = (uv.x() - params_[4]) / params_[2], my = (uv.y() - params_[5]) / params_[3];
  const double r2 = mx * mx + my * my;
  const double s = 1.0 - (2.0 * alpha - 1.0) * beta * r2;
  if (!(s >= 0.0)) return false;
  const double mz = (1.0 - beta * alpha * alpha * r2) / (alpha * std::sqrt(s) + 1.0 - alpha);
  const Eigen::Vector3d p(mx, my, mz);
  const double rho = std::sqrt(beta * r2 + mz * mz);
  if (!(mz > -w_ * rho)) return false;
  *bearing_C = p.normalized();
  return true;
}

}  // namespace vic
