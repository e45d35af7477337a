// Unified omnidirectional camera (Mei & Rives 2007; Kalibr's OmniProjection) with none or radtan
// distortion.
//
//   params = [xi fu fv cu cv | k1 k2 p1 p2 (radtan)]
//   d = |p|,  m = (X, Y) / (Z + xi d),  m_d = distort(m) (models/distortion.hpp),
//   uv = (fu m_d.x + cu, fv m_d.y + cv)
//
// Domain: Z > -min(xi, 1/xi) d (for xi = 0: Z > 0), where the map from the unit sphere to m is
// one-to-one (for xi > 1 its radius stops growing at Z / d = -1/xi), and m inside the distortion's
// domain. Parameters: xi >= 0, fu, fv > 0.
//   unproject: m from undistortion, r2 = |m|^2, the sphere point
//   ((xi + sqrt(1 + (1 - xi^2) r2)) / (1 + r2)) (m.x, m.y, 1) - (0, 0, xi), rejected outside the domain.
#pragma once

#include "models/camera.hpp"
#include "models/distortion.hpp"

namespace vic {

class OmniCamera final : public CameraModel {
 public:
  // params: 5 + Distortion::num_coeffs(distortion) values; distortion kNone or kRadTan.
  OmniCamera(Distortion::Type distortion, const Eigen::VectorXd& params, int width, int height);

  vic_camera_model type() const override;
  const char* camera_model_name() const override { return "omni"; }
  const char* distortion_model_name() const override;
  int num_intrinsics() const override { return 5; }

  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC = nullptr,
               Matrix2Xd* d_uv_d_params = nullptr) const override;
  bool unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const override;
  std::unique_ptr<CameraModel> clone() const override { return std::make_unique<OmniCamera>(*this); }

 protected:
  void validate(const Eigen::VectorXd& params) const override;
  void params_changed() override;

 private:
  bool in_domain(const Eigen::Vector3d& p_C) const;

  Distortion::Type distortion_type_;
  Distortion distortion_;
};

}  // namespace vic
