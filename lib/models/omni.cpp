#include "models/omni.hpp"

#include <cmath>

#include "common/error.hpp"

namespace vic {

OmniCamera::OmniCamera(Distortion::Type distortion, const Eigen::VectorXd& params, int width, int height)
    : CameraModel(params, width, height), distortion_type_(distortion) {
  if (distortion == Distortion::Type::kEquidistant) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera omni: distortion must be none or radtan");
  }
  const int expected = 5 + Distortion::num_coeffs(distortion);
  if (params.size() != expected) {
    throw Error(VIC_ERROR_BAD_INPUT, std::string("camera omni-") + distortion_model_name() + ": expected " +
                                         std::to_string(expected) + " parameters, got " +
                                         std::to_string(params.size()));
  }
  init();
}

vic_camera_model OmniCamera::type() const {
  return distortion_type_ == Distortion::Type::kRadTan ? VIC_CAMERA_OMNI_RADTAN : VIC_CAMERA_OMNI;
}

const char* OmniCamera::distortion_model_name() const {
  return distortion_type_ == Distortion::Type::kRadTan ? "radtan" : "none";
}

void OmniCamera::validate(const Eigen::VectorXd& params) const {
  if (!(params[0] >= 0.0)) throw Error(VIC_ERROR_BAD_INPUT, "camera omni: xi must be >= 0");
  if (!(params[1] > 0.0) || !(params[2] > 0.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera omni: focal lengths fu, fv must be positive");
  }
}

void OmniCamera::params_changed() { distortion_ = Distortion(distortion_type_, params_.data() + 5); }

bool OmniCamera::in_domain(const Eigen::Vector3d& p_C) const {
  const double xi = params_[0];
  const double w = xi <= 1.0 ? xi : 1.0 / xi;
  return p_C.z() > -w * p_C.norm();
}

bool OmniCamera::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC,
                         Matrix2Xd* d_uv_d_params) const {
  if (!in_domain(p_C)) return false;
  const double xi = params_[0], fu = params_[1], fv = params_[2], cu = params_[3], cv = params_[4];
  const double X = p_C.x(), Y = p_C.y(), Z = p_C.z();
  const double d = p_C.norm();
  const double den = Z + xi * d;
  const double inv_den = 1.0 / den;
  const Eigen::Vector2d m(X * inv_den, Y * inv_den);
  Eigen::Vector2d m_d;
  Eigen::Matrix2d d_md_d_m;
  Distortion::Matrix24d d_md_d_k;
  const bool need_d_m = d_uv_d_pC || d_uv_d_params;
  if (!distortion_.distort(m, &m_d, need_d_m ? &d_md_d_m : nullptr, d_uv_d_params ? &d_md_d_k : nullptr)) {
    return false;
  }
  *uv << fu * m_d.x() + cu, fv * m_d.y() + cv;
  if (!std::isfinite(uv->x()) || !std::isfinite(uv->y())) return false;
  if (!need_d_m) return true;
  const Eigen::Matrix2d F_D = Eigen::Vector2d(fu, fv).asDiagonal() * d_md_d_m;  // d uv / d m
  if (d_uv_d_pC) {
    // m = (X, Y) / den, d den / dp = e_z + xi p / d.
    const Eigen::RowVector3d d_den_d_p = Eigen::RowVector3d(0.0, 0.0, 1.0) + (xi / d) * p_C.transpose();
    Matrix23d d_m_d_p = -m * d_den_d_p * inv_den;
    d_m_d_p(0, 0) += inv_den;
    d_m_d_p(1, 1) += inv_den;
    *d_uv_d_pC = F_D * d_m_d_p;
  }
  if (d_uv_d_params) {
    if (d_uv_d_params->cols() != num_params()) d_uv_d_params->resize(2, num_params());
    auto& J = *d_uv_d_params;
    J.col(0) = F_D * (-m * (d * inv_den));  // d m / d xi = -m d / den
    J.middleCols<4>(1) << m_d.x(), 0.0, 1.0, 0.0,  //
        0.0, m_d.y(), 0.0, 1.0;
    const int nk = distortion_.num_coeffs();
    if (nk > 0) {
      J.block(0, 5, 1, nk) = fu * d_md_d_k.block(0, 0, 1, nk);
      J.block(1, 5, 1, nk) = fv * d_md_d_k.block(1, 0, 1, nk);
    }
  }
  return true;
}

bool OmniCamera::unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const {
  const double xi = params_[0];
  const Eigen::Vector2d m_d((uv.x() - params_[3]) / params_[1], (uv.y() - params_[4]) / params_[2]);
  Eigen::Vector2d m;
  if (!distortion_.undistort(m_d, &m)) return false;
  const double r2 = m.squaredNorm();
  const double disc = 1.0 + (1.0 - xi * xi) * r2;
  if (!(disc >= 0.0)) return false;
  const double factor = (xi + std::sqrt(disc)) / (1.0 + r2);
  const Eigen::Vector3d p(factor * m.x(), factor * m.y(), factor - xi);
  if (!in_domain(p)) return false;
  *bearing_C = p.normalized();
  return true;
}

}  // namespace vic
