// Per-leg kinematics of the abad (x) - hip (y) - knee (y) leg.
//
// In the hip frame the foot is  p = Rx(q0) (a + b(q1, q2))  with
//   a = (0, side (l_abad + knee_y_offset), 0)                      (offsets along y, untouched by Ry)
//   b = Ry(q1) ((0, 0, -l_hip) + Ry(q2) (0, 0, -l_knee))
#include "model/robot_model.h"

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

}  // namespace cheetah
