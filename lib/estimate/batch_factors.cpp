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

namespace {

// The integrator's parameter column (imu_integration.hpp order) of each inertial parameter after the
// two tilt components (full-vector order: timeshift, then the IMU groups).
struct ImuColumnMap {
  int column[kImuParamDim];
  ImuColumnMap() {
    column[0] = kImuParamTimeshift;
    const ParamGroup groups[5] = {ParamGroup::kGyroScale, ParamGroup::kGyroMisalignment, ParamGroup::kGyroGSensitivity,
                                  ParamGroup::kAccelScale, ParamGroup::kAccelMisalignment};
    for (ParamGroup g : groups) {
      const int o = param_group_offset(g) - kInertialFirstParam - 2;
      for (int i = 0; i < kParamGroupDim[static_cast<int>(g)]; ++i) {
        int r, c;
        if (g == ParamGroup::kGyroGSensitivity) {
          column[o + i] = kImuParamTg + i;
          continue;
        }
        imu_group_entry(g, i, &r, &c);
        if (g == ParamGroup::kAccelScale || g == ParamGroup::kAccelMisalignment) {
          column[o + i] = kImuParamSa + 3 * r + c;
        } else {
          int j = 0, rr, cc;
          for (;; ++j) {
            sg_entry(j, &rr, &cc);
            if (rr == r && cc == c) break;
          }
          column[o + i] = kImuParamSg + j;
        }
      }
    }
  }
};
const ImuColumnMap kImuColumns;

}  // namespace

void apply_parameter_step(const VectorFullParams& d, BatchParameters* p) {
  p->R_C_B = p->R_C_B * Exp(Eigen::Vector3d(d.segment<3>(param_group_offset(ParamGroup::kExtrinsicRotation))));
  p->p_B_C += d.segment<3>(param_group_offset(ParamGroup::kExtrinsicTranslation));
  const int o_g = param_group_offset(ParamGroup::kGravityDirection);
  p->R_T_W = p->R_T_W * Exp(Eigen::Vector3d(d(o_g), d(o_g + 1), 0.0));
  p->timeshift += d(param_group_offset(ParamGroup::kTimeshift));
  for (ParamGroup g : {ParamGroup::kGyroScale, ParamGroup::kGyroMisalignment}) {
    for (int i = 0; i < 3; ++i) {
      int r, c;
      imu_group_entry(g, i, &r, &c);
      p->imu.S_g(r, c) += d(param_group_offset(g) + i);
    }
  }
  for (ParamGroup g : {ParamGroup::kAccelScale, ParamGroup::kAccelMisalignment}) {
    for (int i = 0; i < kParamGroupDim[static_cast<int>(g)]; ++i) {
      int r, c;
      imu_group_entry(g, i, &r, &c);
      p->imu.S_a(r, c) += d(param_group_offset(g) + i);
    }
  }
  const int o_tg = param_group_offset(ParamGroup::kGyroGSensitivity);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p->imu.T_g(r, c) += d(o_tg + 3 * r + c);
  }
  p->line_delay += d(param_group_offset(ParamGroup::kLineDelay));
  p->camera_params += d.segment(kFixedParamDim, p->camera_params.size());
}

Eigen::VectorXd parameter_group_value(const BatchParameters& p, ParamGroup g) {
  switch (g) {
    case ParamGroup::kExtrinsicRotation: return Eigen::VectorXd::Zero(3);
    case ParamGroup::kGravityDirection: return Eigen::VectorXd::Zero(2);
    case ParamGroup::kExtrinsicTranslation: return p.p_B_C;
    case ParamGroup::kTimeshift: return Eigen::VectorXd::Constant(1, p.timeshift);
    case ParamGroup::kLineDelay: return Eigen::VectorXd::Constant(1, p.line_delay);
    case ParamGroup::kCameraIntrinsics: return p.camera_params;
    case ParamGroup::kGyroGSensitivity: {
      Eigen::VectorXd v(9);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) v(3 * r + c) = p.imu.T_g(r, c);
      }
      return v;
    }
    default: break;
  }
  const int n = kParamGroupDim[static_cast<int>(g)];
  const bool gyro = g == ParamGroup::kGyroScale || g == ParamGroup::kGyroMisalignment;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    int r, c;
    imu_group_entry(g, i, &r, &c);
    v(i) = gyro ? p.imu.S_g(r, c) : p.imu.S_a(r, c);
  }
  return v;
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

bool visual_residual_rolling(const CameraModel& camera, const NavState& x, const Eigen::Vector3d& w_B,
                             const Eigen::Matrix3d& R_C_B, const Eigen::Vector3d& p_B_C, double line_delay,
                             const Eigen::Vector3d& p_T, const Eigen::Vector2d& uv, Eigen::Vector2d* e,
                             VisualJacobians* J, bool with_camera) {
  // The corner's exposure offset (conventions.md), from its measured row.
  const double row_offset = uv.y() - 0.5 * camera.height();
  const double dt = row_offset * line_delay;
  const Eigen::Matrix3d R_B_T = Exp(Eigen::Vector3d(-dt * w_B)) * x.R_T_B.transpose();  // R_T_B(dt)^T
  const Eigen::Vector3d d_T = p_T - x.p_T_B - dt * x.v_T_B;
  const Eigen::Vector3d y = R_B_T * d_T;
  const Eigen::Vector3d q_B = y - p_B_C;
  Eigen::Vector2d uv_hat;
  Matrix23d d_uv_d_pC;
  if (!camera.project(R_C_B * q_B, &uv_hat, J ? &d_uv_d_pC : nullptr, J && with_camera ? &J->camera : nullptr)) {
    return false;
  }
  *e = uv_hat - uv;
  if (!J) return true;
  const Matrix23d A = d_uv_d_pC * R_C_B;
  const Matrix23d A_R = A * R_B_T;
  // R_T_B = Exp(dtheta) R^: R_B_T(dt) d_T ~= R^_B_T(dt) (d_T + [d_T]_x dtheta).
  J->state.leftCols<3>() = A_R * skew(d_T);
  J->state.middleCols<3>(3) = -A_R;
  J->state.rightCols<3>() = -dt * A_R;
  J->extrinsic.leftCols<3>() = -A * skew(q_B);
  J->extrinsic.rightCols<3>() = -A;
  // d y / d dt = -w_B x y - R_B_T(dt) v_T_B.
  J->line_delay = A * (-w_B.cross(y) - R_B_T * x.v_T_B) * row_offset;
  return true;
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
  for (int i = 0; i < kImuParamDim; ++i) {
    const int c = kImuColumns.column[i];
    J->params.col(2 + i).head<3>() = -Jr_inv_e * pred.J_nav.col(c).head<3>();
    J->params.col(2 + i).tail<6>() = -pred.J_nav.col(c).tail<6>();
  }
}

}  // namespace vic
