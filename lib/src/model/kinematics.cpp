// Per-leg kinematics of the abad (x) - hip (y) - knee (y) leg.
//
// In the hip frame the foot is  p = Rx(q0) (a + b(q1, q2))  with
//   a = (0, side (l_abad + knee_y_offset), 0)                      (offsets along y, untouched by Ry)
//   b = Ry(q1) ((0, 0, -l_hip) + Ry(q2) (0, 0, -l_knee))
#include "model/robot_model.h"

#include <algorithm>
#include <cmath>

namespace cheetah {
namespace {

struct LegTrig {
  double s0, c0, s1, c1, s12, c12;
  explicit LegTrig(const Eigen::Vector3d& q)
      : s0(std::sin(q[0])), c0(std::cos(q[0])), s1(std::sin(q[1])), c1(std::cos(q[1])),
        s12(std::sin(q[1] + q[2])), c12(std::cos(q[1] + q[2])) {}
};

// The vector a + b in the abad-rotated frame.
Eigen::Vector3d planar_foot(const LegParams& leg, const LegTrig& t) {
  return {-leg.l_hip * t.s1 - leg.l_knee * t.s12, leg.side * (leg.l_abad + leg.knee_y_offset),
          -leg.l_hip * t.c1 - leg.l_knee * t.c12};
}

Eigen::Vector3d rot_x(const LegTrig& t, const Eigen::Vector3d& v) {
  return {v[0], t.c0 * v[1] - t.s0 * v[2], t.s0 * v[1] + t.c0 * v[2]};
}

Eigen::Vector3d rot_x_deriv(const LegTrig& t, const Eigen::Vector3d& v) {
  return {0.0, -t.s0 * v[1] - t.c0 * v[2], t.c0 * v[1] - t.s0 * v[2]};
}

}  // namespace

Eigen::Vector3d foot_position_hip(const LegParams& leg, const Eigen::Vector3d& q) {
  const LegTrig t(q);
  return rot_x(t, planar_foot(leg, t));
}

Eigen::Vector3d foot_position_body(const LegParams& leg, const Eigen::Vector3d& q) {
  return leg.hip_B + foot_position_hip(leg, q);
}

Eigen::Matrix3d foot_jacobian(const LegParams& leg, const Eigen::Vector3d& q) {
  const LegTrig t(q);
  Eigen::Matrix3d J;
  J.col(0) = rot_x_deriv(t, planar_foot(leg, t));
  J.col(1) = rot_x(t, Eigen::Vector3d(-leg.l_hip * t.c1 - leg.l_knee * t.c12, 0.0,
                                      leg.l_hip * t.s1 + leg.l_knee * t.s12));
  J.col(2) = rot_x(t, Eigen::Vector3d(-leg.l_knee * t.c12, 0.0, leg.l_knee * t.s12));
  return J;
}

Eigen::Vector3d foot_jdot_qdot(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  // p = Rx(q0) v(q1, q2); with qdd = 0:  pdd = Rx'' v qd0^2 + 2 Rx' vdot qd0 + Rx vddot.
  const LegTrig t(q);
  const double qd12 = qd[1] + qd[2];
  const Eigen::Vector3d v = planar_foot(leg, t);
  const Eigen::Vector3d v_dot(-leg.l_hip * t.c1 * qd[1] - leg.l_knee * t.c12 * qd12, 0.0,
                              leg.l_hip * t.s1 * qd[1] + leg.l_knee * t.s12 * qd12);
  const Eigen::Vector3d v_ddot(leg.l_hip * t.s1 * qd[1] * qd[1] + leg.l_knee * t.s12 * qd12 * qd12, 0.0,
                               leg.l_hip * t.c1 * qd[1] * qd[1] + leg.l_knee * t.c12 * qd12 * qd12);
  const Eigen::Vector3d v_yz(0.0, v[1], v[2]);
  return -rot_x(t, v_yz) * (qd[0] * qd[0]) + 2.0 * qd[0] * rot_x_deriv(t, v_dot) + rot_x(t, v_ddot);
}

LegLinkFrames leg_link_frames(const LegParams& leg, const Eigen::Vector3d& q) {
  LegLinkFrames f;
  f.R[0] = Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitX()).toRotationMatrix();
  f.R[1] = f.R[0] * Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitY()).toRotationMatrix();
  f.R[2] = f.R[1] * Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitY()).toRotationMatrix();
  f.axis[0] = Eigen::Vector3d::UnitX();
  f.axis[1] = f.axis[2] = f.R[0].col(1);
  f.origin[0] = Eigen::Vector3d::Zero();
  f.origin[1] = f.R[0] * Eigen::Vector3d(0.0, leg.side * leg.l_abad, 0.0);
  f.origin[2] = f.origin[1] + f.R[1] * Eigen::Vector3d(0.0, leg.side * leg.knee_y_offset, -leg.l_hip);
  const LinkInertia* links[3] = {&leg.abad, &leg.thigh, &leg.shank};
  for (int i = 0; i < 3; ++i) {  // link i is moved by joints 0..i
    f.com[i] = f.origin[i] + f.R[i] * links[i]->com;
    f.I[i] = f.R[i] * links[i]->inertia * f.R[i].transpose();
    f.Jv[i].setZero();
    f.Jw[i].setZero();
    for (int j = 0; j <= i; ++j) {
      f.Jv[i].col(j) = f.axis[j].cross(f.com[i] - f.origin[j]);
      f.Jw[i].col(j) = f.axis[j];
    }
  }
  return f;
}

Eigen::Matrix3d leg_mass_matrix(const LegParams& leg, const Eigen::Vector3d& q) {
  return leg_mass_matrix(leg, leg_link_frames(leg, q));
}

Eigen::Matrix3d leg_mass_matrix(const LegParams& leg, const LegLinkFrames& f) {
  // Composite of the three links: M = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i.
  const LinkInertia* links[3] = {&leg.abad, &leg.thigh, &leg.shank};
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i)
    M += links[i]->mass * f.Jv[i].transpose() * f.Jv[i] + f.Jw[i].transpose() * f.I[i] * f.Jw[i];
  // Rotors spin at N qd about the joint axis: kinetic energy 1/2 N^2 I_rotor qd^2 (gyroscopic coupling between
  // a rotor and the joints upstream of it is neglected, as in the thesis' leg model).
  for (int j = 0; j < 3; ++j) M(j, j) += leg.gear_ratio[j] * leg.gear_ratio[j] * leg.rotor_inertia[j];
  return 0.5 * (M + M.transpose());
}

Eigen::Matrix3d foot_op_space_inertia(const LegParams& leg, const Eigen::Vector3d& q, bool* singular) {
  const Eigen::Matrix3d J = foot_jacobian(leg, q);
  const Eigen::Matrix3d M = leg_mass_matrix(leg, q);
  const Eigen::Matrix3d Minv_Jt = M.ldlt().solve(J.transpose());
  Eigen::Matrix3d inv_lambda = J * Minv_Jt;
  inv_lambda = 0.5 * (inv_lambda + inv_lambda.transpose());
  // J M^-1 J^T is positive semidefinite; it loses rank where J does (straight knee), and Lambda is unbounded
  // along the lost direction.  Invert through the eigen-decomposition with the eigenvalues floored.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inv_lambda);
  const Eigen::Vector3d ev = es.eigenvalues();
  const double floor = kOpSpaceRankTolerance * ev.maxCoeff();
  if (singular) *singular = !(ev.minCoeff() > floor);
  const Eigen::Vector3d inv_ev = ev.cwiseMax(floor).cwiseInverse();
  return es.eigenvectors() * inv_ev.asDiagonal() * es.eigenvectors().transpose();
}

bool inverse_kinematics(const LegParams& leg, const Eigen::Vector3d& p_hip, Eigen::Vector3d* q_out) {
  if (!q_out) return false;
  if (!p_hip.allFinite()) {
    *q_out = leg.q_stand;
    return false;
  }
  bool reachable = true;
  // 1. Abad: in the y-z plane the foot is Rx(q0) (side d, z_a) with z_a <= 0 (foot below the hip axis).
  const double d = leg.side * (leg.l_abad + leg.knee_y_offset);
  const double r_yz_sq = p_hip[1] * p_hip[1] + p_hip[2] * p_hip[2];
  double z_a_sq = r_yz_sq - d * d;
  if (z_a_sq < 0.0) {
    reachable = false;  // closer to the abad axis than the lateral offset allows
    z_a_sq = 0.0;
  }
  const double z_a = -std::sqrt(z_a_sq);
  const double q0 = std::atan2(p_hip[2], p_hip[1]) - std::atan2(z_a, d);
  // 2. Knee from the distance hip joint -> foot in the leg plane; knee-backward branch (q2 >= 0).
  const double x_a = p_hip[0];
  const double l1 = leg.l_hip, l2 = leg.l_knee;
  const double dist_sq = x_a * x_a + z_a * z_a;
  double c2 = (dist_sq - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  const double tol = 1e-12;
  if (c2 > 1.0 + tol || c2 < -1.0 - tol) reachable = false;
  c2 = std::clamp(c2, -1.0, 1.0);
  const double q2 = std::acos(c2);
  // 3. Hip: the vector (-x_a, -z_a) sits at angle q1 + atan2(l2 sin q2, l1 + l2 cos q2) (angle from -z toward +x).
  // For an unreachable distance this points the clamped (straight or folded) leg at the target: the closest foot.
  const double q1 = std::atan2(-x_a, -z_a) - std::atan2(l2 * std::sin(q2), l1 + l2 * c2);
  auto wrap = [](double a) { return std::atan2(std::sin(a), std::cos(a)); };
  *q_out = Eigen::Vector3d(wrap(q0), wrap(q1), q2);
  return reachable;
}

}  // namespace cheetah
