#include "models/pinhole.hpp"

#include <cmath>

#include "common/error.hpp"

namespace vic {

PinholeCamera::PinholeCamera(Distortion::Type distortion, const Eigen::VectorXd& params, int width,
                             int height)
    : CameraModel(params, width, height), distortion_type_(distortion) {
  const int expected = 4 + Distortion::num_coeffs(distortion);
  if (params.size() != expected) {
    throw Error(VIC_ERROR_BAD_INPUT, std::string("camera pinhole-") + distortion_model_name() + ": expected " +
                                         std::to_string(expected) + " parameters, got " +
                                         std::to_string(params.size()));
  }
  init();
}

vic_camera_model PinholeCamera::type() const {
  switch (distortion_type_) {
    case Distortion::Type::kNone: return VIC_CAMERA_PINHOLE;
    case Distortion::Type::kRadTan: return VIC_CAMERA_PINHOLE_RADTAN;
    case Distortion::Type::kEquidistant: return VIC_CAMERA_PINHOLE_EQUIDISTANT;
  }
  return VIC_CAMERA_PINHOLE;
}

const char* PinholeCamera::distortion_model_name() const {
  switch (distortion_type_) {
    case Distortion::Type::kNone: return "none";
    case Distortion::Type::kRadTan: return "radtan";
    case Distortion::Type::kEquidistant: return "equidistant";
  }
  return "none";
}

void PinholeCamera::validate(const Eigen::VectorXd& params) const {
  if (!(params[0] > 0.0) || !(params[1] > 0.0)) {
    throw Error(VIC_ERROR_BAD_INPUT, "camera pinhole: focal lengths fu, fv must be positive");
  }
}

void PinholeCamera::params_changed() { distortion_ = Distortion(distortion_type_, params_.data() + 4); }

bool PinholeCamera::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC,
                            Matrix2Xd* d_uv_d_params) const {
  const double X = p_C.x(), Y = p_C.y(), Z = p_C.z();
  if (!(Z > 0.0)) return false;
  const double fu = params_[0], fv = params_[1], cu = params_[2], cv = params_[3];
  const double inv_z = 1.0 / Z;
  const Eigen::Vector2d m(X * inv_z, Y * inv_z);
  Eigen::Vector2d m_d;
  Eigen::Matrix2d d_md_d_m;
  Distortion::Matrix24d d_md_d_k;
  if (!distortion_.distort(m, &m_d, d_uv_d_pC ? &d_md_d_m : nullptr, d_uv_d_params ? &d_md_d_k : nullptr)) {
    return false;
  }
  *uv << fu * m_d.x() + cu, fv * m_d.y() + cv;
  if (!std::isfinite(uv->x()) || !std::isfinite(uv->y())) return false;
  if (d_uv_d_pC) {
    Matrix23d d_m_d_p;
    d_m_d_p << inv_z, 0.0, -m.x() * inv_z,  //
        0.0, inv_z, -m.y() * inv_z;
    const Eigen::Matrix2d F = Eigen::Vector2d(fu, fv).asDiagonal();
    *d_uv_d_pC = F * d_md_d_m * d_m_d_p;
  }
  if (d_uv_d_params) {
    if (d_uv_d_params->cols() != num_params()) d_uv_d_params->resize(2, num_params());
    auto& J = *d_uv_d_params;
    J.leftCols<4>() << m_d.x(), 0.0, 1.0, 0.0,  //
        0.0, m_d.y(), 0.0, 1.0;
    const int nk = distortion_.num_coeffs();
    if (nk > 0) {
      J.block(0, 4, 1, nk) = fu * d_md_d_k.block(0, 0, 1, nk);
      J.block(1, 4, 1, nk) = fv * d_md_d_k.block(1, 0, 1, nk);
    }
  }
  return true;
}

bool PinholeCamera::unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const {
  const Eigen::Vector2d m_d((uv.x() - params_[2]) / params_[0], (uv.y() - params_[3]) / params_[1]);
  Eigen::Vector2d m;
  if (!distortion_.undistort(m_d, &m)) return false;
  *bearing_C = Eigen::Vector3d(m.x(), m.y(), 1.0).normalized();
  return true;
}

}  // namespace vic
