#include "estimate/batch_factors.hpp"

#include <Eigen/Geometry>

#include "math/so3.hpp"

namespace vic {

Eigen::Vector3d BatchParameters::g_T() const { return R_T_W * Eigen::Vector3d(0.0, 0.0, -gravity); }

Eigen::Matrix<double, 3, 2> BatchParameters::d_gT_d_tilt() const {
  // Exp(d) g_W ~= g_W - [g_W]_x d.
  const Eigen::Matrix3d M = -R_T_W * skew(Eigen::Vector3d(0.0, 0.0, -gravity));
  return M.leftCols<2>();
}

void apply_state_step(const Vector15d& d, NavState* x) {
  x->R_T_B = Exp(Eigen::Vector3d(d.segment<3>(0))) * x->R_T_B;
  x->p_T_B += d.segment<3>(3);
  x->v_T_B += d.segment<3>(6);
  x->b_g += d.segment<3>(9);
  x->b_a += d.segment<3>(12);
}

void apply_parameter_step(const VectorFullParams& d, BatchParameters* p) {
  p->R_C_B = p->R_C_B * Exp(Eigen::Vector3d(d.segment<3>(param_group_offset(ParamGroup::kExtrinsicRotation))));
  p->p_B_C += d.segment<3>(param_group_offset(ParamGroup::kExtrinsicTranslation));
  const int o_g = param_group_offset(ParamGroup::kGravityDirection);
  p->R_T_W = p->R_T_W * Exp(Eigen::Vector3d(d(o_g), d(o_g + 1), 0.0));
  p->timeshift += d(param_group_offset(ParamGroup::kTimeshift));
  const int o_sg = param_group_offset(ParamGroup::kGyroScaleMisalignment);
  for (int i = 0; i < 6; ++i) {
    int r, c;
    sg_entry(i, &r, &c);
    p->imu.S_g(r, c) += d(o_sg + i);
  }
  const int o_tg = param_group_offset(ParamGroup::kGyroGSensitivity);
  const int o_sa = param_group_offset(ParamGroup::kAccelScaleMisalignment);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      p->imu.T_g(r, c) += d(o_tg + 3 * r + c);
      p->imu.S_a(r, c) += d(o_sa + 3 * r + c);
    }
  }
}

bool visual_residual(const CameraModel& camera, const NavState& x, const Eigen::Matrix3d& R_C_B,
                     const Eigen::Vector3d& p_B_C, const Eigen::Vector3d& p_T, const Eigen::Vector2d& uv,
                     Eigen::Vector2d* e, Eigen::Matrix<double, 2, 6>* J_state,
                     Eigen::Matrix<double, 2, 6>* J_extrinsic) {
  // Nikolic 2016 eq. 5c.
  const Eigen::Vector3d d_T = p_T - x.p_T_B;
  const Eigen::Matrix3d R_B_T = x.R_T_B.transpose();
  const Eigen::Vector3d q_B = R_B_T * d_T - p_B_C;
  const Eigen::Vector3d p_C = R_C_B * q_B;
  Eigen::Vector2d uv_hat;
  Matrix23d d_uv_d_pC;
  const bool want = J_state != nullptr || J_extrinsic != nullptr;
  if (!camera.project(p_C, &uv_hat, want ? &d_uv_d_pC : nullptr)) return false;
  *e = uv_hat - uv;
  if (!want) return true;
  const Matrix23d A = d_uv_d_pC * R_C_B;  // d e / d q_B
  if (J_state) {
    // R_T_B = Exp(dtheta) R^: R_B_T d_T ~= R^_B_T (d_T + [d_T]_x dtheta).
    const Matrix23d A_R = A * R_B_T;
    J_state->leftCols<3>() = A_R * skew(d_T);
    J_state->rightCols<3>() = -A_R;
  }
  if (J_extrinsic) {
    // R_C_B = R^ Exp(d): p_C ~= R^ (q_B - [q_B]_x d).
    J_extrinsic->leftCols<3>() = -A * skew(q_B);
    J_extrinsic->rightCols<3>() = -A;
  }
  return true;
}

bool visual_residual_factored(const CameraModel& camera, const Eigen::Matrix3d& R_B_T, const Eigen::Vector3d& p_T_B,
                              const Eigen::Matrix3d& R_C_B, const Eigen::Vector3d& p_B_C, const Eigen::Vector3d& p_T,
                              const Eigen::Vector2d& uv, Eigen::Vector2d* e, Eigen::Matrix<double, 2, 6>* G) {
  const Eigen::Vector3d q_B = R_B_T * (p_T - p_T_B) - p_B_C;
  Eigen::Vector2d uv_hat;
  Matrix23d d_uv_d_pC;
  if (!camera.project(R_C_B * q_B, &uv_hat, &d_uv_d_pC)) return false;
  *e = uv_hat - uv;
  const Matrix23d A = d_uv_d_pC * R_C_B;
  G->leftCols<3>() = A;
  // A [q]_x, row by row: a^T [q]_x = ([q]_x^T a)^T = (a x q)^T.
  G->block<1, 3>(0, 3) = A.row(0).transpose().cross(q_B).transpose();
  G->block<1, 3>(1, 3) = A.row(1).transpose().cross(q_B).transpose();
  return true;
}

Eigen::Matrix<double, 6, 12> visual_frame_map(const Eigen::Matrix3d& R_B_T, const Eigen::Vector3d& p_B_C) {
  Eigen::Matrix<double, 6, 12> T = Eigen::Matrix<double, 6, 12>::Zero();
  T.block<3, 3>(0, 0) = skew(p_B_C) * R_B_T;
  T.block<3, 3>(0, 3) = -R_B_T;
  T.block<3, 3>(0, 9) = -Eigen::Matrix3d::Identity();
  T.block<3, 3>(3, 0) = R_B_T;
  T.block<3, 3>(3, 6) = -Eigen::Matrix3d::Identity();
  return T;
}

void inertial_residual(const NavState& prev, const NavState& cur, const ImuPrediction& pred,
                       const Eigen::Matrix<double, 3, 2>& d_gT_d_tilt, Vector15d* e, InertialJacobians* J) {
  const NavState& x_pred = pred.end;
  const Eigen::Vector3d e_theta = Log(cur.R_T_B * x_pred.R_T_B.transpose());
  e->segment<3>(0) = e_theta;
  e->segment<3>(3) = cur.p_T_B - x_pred.p_T_B;
  e->segment<3>(6) = cur.v_T_B - x_pred.v_T_B;
  e->segment<3>(9) = cur.b_g - prev.b_g;
  e->segment<3>(12) = cur.b_a - prev.b_a;
  if (!J) return;
  // Log(Exp(a) Exp(e) Exp(-b)) ~= e + Jl^-1(e) a - Jr^-1(e) b.
  const Eigen::Matrix3d Jl_inv_e = Jl_inv(e_theta);
  const Eigen::Matrix3d Jr_inv_e = Jr_inv(e_theta);
  J->prev.topRows<3>() = -Jr_inv_e * pred.Phi_nav.topRows<3>();
  J->prev.bottomRows<6>() = -pred.Phi_nav.bottomRows<6>();
  J->cur.setIdentity();
  J->cur.topLeftCorner<3, 3>() = Jl_inv_e;
  // Gravity enters the prediction linearly: d(p, v)_pred / d g_T = (dt^2 / 2, dt) I.
  const double dt = pred.dt;
  J->params.leftCols<2>().topRows<3>().setZero();
  J->params.leftCols<2>().middleRows<3>(3) = -0.5 * dt * dt * d_gT_d_tilt;
  J->params.leftCols<2>().bottomRows<3>() = -dt * d_gT_d_tilt;
  J->params.rightCols<kImuParamDim>().topRows<3>() = -Jr_inv_e * pred.J_nav.topRows<3>();
  J->params.rightCols<kImuParamDim>().bottomRows<6>() = -pred.J_nav.bottomRows<6>();
}

}  // namespace vic
