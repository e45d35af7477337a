// Pinhole camera with none, radtan or equidistant distortion (Kalibr's PinholeProjection with
// NoDistortion / RadialTangentialDistortion / EquidistantDistortion).
//
//   params = [fu fv cu cv | k1 k2 p1 p2 (radtan) | k1 k2 k3 k4 (equidistant)]
//   m = (X / Z, Y / Z),  m_d = distort(m) (models/distortion.hpp),  uv = (fu m_d.x + cu, fv m_d.y + cv)
//
// Domain: Z > 0 and m inside the distortion's domain (radtan: r2 below the radial map's fold;
// equidistant: theta = atan |m| below the first stationary point of theta_d). Parameters: fu, fv > 0.
#pragma once

#include "models/camera.hpp"
#include "models/distortion.hpp"

namespace vic {

class PinholeCamera final : public CameraModel {
 public:
  // params: 4 + Distortion::num_coeffs(distortion) values; throws vic::Error(VIC_ERROR_BAD_INPUT).
  PinholeCamera(Distortion::Type distortion, const Eigen::VectorXd& params, int width, int height);

  vic_camera_model type() const override;
  const char* camera_model_name() const override { return "pinhole"; }
  const char* distortion_model_name() const override;
  int num_intrinsics() const override { return 4; }

  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv, Matrix23d* d_uv_d_pC = nullptr,
               Matrix2Xd* d_uv_d_params = nullptr) const override;
  bool unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* bearing_C) const override;
  std::unique_ptr<CameraModel> clone() const override { return std::make_unique<PinholeCamera>(*this); }

 protected:
  void validate(const Eigen::VectorXd& params) const override;
  void params_changed() override;

 private:
  Distortion::Type distortion_type_;
  Distortion distortion_;
};

}  // namespace vic
