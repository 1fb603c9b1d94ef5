#include "legctl/leg_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "legctl/leg_dynamics.h"

namespace cheetah {
namespace {

void check_params(const LegControllerParams& p) {
  const double v[] = {p.omega_swing, p.zeta_swing, p.kp_joint_swing, p.kd_joint_swing, p.kd_joint_stance,
                      p.kd_safe, p.kp_max, p.kd_max, p.friction_speed_rad_s};
  for (double x : v)
    if (!(x >= 0.0) || !std::isfinite(x))
      throw std::invalid_argument("LegControllerParams: gains must be finite and >= 0");
  if (!(p.lambda_max_kg > 0.0) || !std::isfinite(p.lambda_max_kg))
    throw std::invalid_argument("LegControllerParams: lambda_max_kg must be finite and > 0");
  if (!p.gravity_W.allFinite()) throw std::invalid_argument("LegControllerParams: gravity_W not finite");
}

// Joint velocity for a foot velocity, damped near singularities.
Eigen::Vector3d joint_rate(const Eigen::Matrix3d& J, const Eigen::Vector3d& v) {
  const Eigen::Matrix3d A = J * J.transpose() + 1e-6 * Eigen::Matrix3d::Identity();
  return J.transpose() * A.ldlt().solve(v);
}

// Lambda = (J M^-1 J^T)^-1 with the eigenvalues of J M^-1 J^T floored at 1 / lambda_max: bounded everywhere,
// equal to foot_op_space_inertia away from a straight knee.
Eigen::Matrix3d bounded_op_space_inertia(const LegParams& leg, const LegLinkFrames& frames, const Eigen::Matrix3d& J,
                                         double lambda_max) {
  const Eigen::Matrix3d M = leg_mass_matrix(leg, frames);
  Eigen::Matrix3d inv_lambda = J * M.ldlt().solve(J.transpose());
  inv_lambda = 0.5 * (inv_lambda + inv_lambda.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inv_lambda);
  const Eigen::Vector3d inv_ev = es.eigenvalues().cwiseMax(1.0 / lambda_max).cwiseInverse();
  return es.eigenvectors() * inv_ev.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

LegController::LegController(const RobotModel& model, const LegControllerParams& params)
    : model_(model), params_(params) {
  check_params(params);
}

void LegController::set_params(const LegControllerParams& p) {
  check_params(p);
  params_ = p;
}

void LegController::passive(int leg, const Eigen::Vector3d& q, LegCommand* out) const {
  (void)leg;
  for (int j = 0; j < 3; ++j) {
    JointCommand& c = out->joint[j];
    c.q_des = std::isfinite(q[j]) ? q[j] : 0.0;
    c.qd_des = 0.0;
    c.kp = 0.0;
    c.kd = std::min(params_.kd_safe, params_.kd_max);
    c.tau_ff = 0.0;
  }
  out->tau_unclamped.setZero();
  out->saturated = false;
}

bool LegController::update_leg(int leg, const LegReference& ref, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& qd, const Eigen::Matrix3d& R_WB, LegCommand* out) {
  if (!out) {
    std::snprintf(error_, sizeof error_, "no output command given");
    return false;
  }
  if (leg < 0 || leg >= model_.num_legs()) {
    passive(leg, q, out);
    out->fault = true;
    std::snprintf(error_, sizeof error_, "leg index %d out of range (the model has %d legs)", leg,
                  model_.num_legs());
    return false;
  }
  out->fault = false;
  const bool finite = q.allFinite() && qd.allFinite() && R_WB.allFinite() && ref.p_ref_B.allFinite() &&
                      ref.v_ref_B.allFinite() && ref.a_ref_B.allFinite() && ref.f_grf_B.allFinite();
  if (!finite) {
    passive(leg, q, out);
    out->fault = true;
    std::snprintf(error_, sizeof error_, "non-finite input on leg %d: passive damping command sent", leg);
    return false;
  }
  const LegParams& L = model_.legs[leg];
  const Eigen::Matrix3d J = foot_jacobian(L, q);
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  double kp_joint = 0.0, kd_joint = 0.0;
  Eigen::Vector3d q_des = q, qd_des = Eigen::Vector3d::Zero();

  switch (ref.mode) {
    case LegMode::kPassive:
      passive(leg, q, out);
      error_[0] = 0;
      return true;
    case LegMode::kSwing: {
      const LegLinkFrames frames = leg_link_frames(L, q);
      const Eigen::Matrix3d Lambda = bounded_op_space_inertia(L, frames, J, params_.lambda_max_kg);
      const Eigen::Vector3d p = foot_position_body(L, q);
      const Eigen::Vector3d v = J * qd;
      const Eigen::Vector3d lam = Lambda.diagonal().cwiseMax(0.0);
      const double w = params_.omega_swing;
      const Eigen::Vector3d Kp = w * w * lam;                          // (2.23)
      const Eigen::Vector3d Kd = 2.0 * params_.zeta_swing * w * lam;
      tau = J.transpose() * (Kp.cwiseProduct(ref.p_ref_B - p) + Kd.cwiseProduct(ref.v_ref_B - v));  // (2.21)
      if (params_.feedforward) {
        const Eigen::Vector3d g_B = R_WB.transpose() * params_.gravity_W;
        tau += J.transpose() * (Lambda * (ref.a_ref_B - foot_jdot_qdot(L, q, qd))) +
               leg_coriolis_torque(L, frames, qd) + leg_gravity_torque(L, frames, g_B);  // (2.20)
      }
      Eigen::Vector3d q_ik;
      if (inverse_kinematics(L, ref.p_ref_B - L.hip_B, &q_ik) && q_ik.allFinite()) q_des = q_ik;
      qd_des = joint_rate(J, ref.v_ref_B);
      if (params_.feedforward && params_.friction_speed_rad_s > 0.0)
        tau += leg_joint_friction(L, qd_des, params_.friction_speed_rad_s);
      kp_joint = params_.kp_joint_swing;
      kd_joint = params_.kd_joint_swing;
      break;
    }
    case LegMode::kStance: {
      tau = J.transpose() * (-ref.f_grf_B);  // (2.24) with f_foot = -f_grf
      qd_des = joint_rate(J, ref.v_ref_B);
      kd_joint = params_.kd_joint_stance;
      break;
    }
  }
  out->tau_unclamped = tau;
  out->saturated = false;
  for (int j = 0; j < 3; ++j) {
    JointCommand& c = out->joint[j];
    const double lim = L.tau_max[j];
    c.tau_ff = std::clamp(tau[j], -lim, lim);
    out->saturated |= c.tau_ff != tau[j];
    c.q_des = std::clamp(q_des[j], L.q_min[j], L.q_max[j]);
    c.qd_des = std::clamp(qd_des[j], -L.qd_max[j], L.qd_max[j]);
    c.kp = std::clamp(kp_joint, 0.0, params_.kp_max);
    c.kd = std::clamp(kd_joint, 0.0, params_.kd_max);
  }
  // Belt and braces: a NaN must never leave (e.g. from a degenerate inertia).
  for (const JointCommand& c : out->joint)
    if (!std::isfinite(c.q_des) || !std::isfinite(c.qd_des) || !std::isfinite(c.tau_ff)) {
      passive(leg, q, out);
      out->fault = true;
      std::snprintf(error_, sizeof error_, "non-finite command on leg %d: passive damping command sent", leg);
      return false;
    }
  error_[0] = 0;
  return true;
}

}  // namespace cheetah
