// A known trunk motion on four planted feet, and the sensor readings it produces through the same forward
// kinematics the estimator uses (synthetic ground truth).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>

#include "model/robot_model.h"

namespace cheetah::test {

struct TrunkTruth {
  Eigen::Vector3d p_W, v_W, a_W, omega_B;
  Eigen::Matrix3d R_WB;
};

inline Eigen::Matrix3d rot_rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The trunk sways in all six directions (a few cm, several degrees) around a standing pose.
struct SwayingTrunk {
  double height = 0.28;
  double amp_xyz[3] = {0.02, 0.015, 0.02};
  double freq_xyz[3] = {0.8, 0.6, 1.0};
  double amp_rpy[3] = {0.08, 0.08, 0.10};
  double freq_rpy[3] = {0.5, 0.7, 0.3};

  Eigen::Matrix3d R(double t) const {
    const double two_pi = 2.0 * M_PI;
    return rot_rpy(amp_rpy[0] * std::sin(two_pi * freq_rpy[0] * t),
                   amp_rpy[1] * std::sin(two_pi * freq_rpy[1] * t + 1.0),
                   amp_rpy[2] * std::sin(two_pi * freq_rpy[2] * t));
  }
  TrunkTruth at(double t) const {
    TrunkTruth s;
    const double two_pi = 2.0 * M_PI;
    const double ph[3] = {0.0, 0.5, 0.0};
    for (int k = 0; k < 3; ++k) {
      const double w = two_pi * freq_xyz[k];
      s.p_W[k] = amp_xyz[k] * std::sin(w * t + ph[k]);
      s.v_W[k] = amp_xyz[k] * w * std::cos(w * t + ph[k]);
      s.a_W[k] = -amp_xyz[k] * w * w * std::sin(w * t + ph[k]);
    }
    s.p_W.z() += height;
    s.R_WB = R(t);
    const double h = 1e-5;
    const Eigen::Matrix3d dR = (R(t + h) - R(t - h)) / (2.0 * h);
    const Eigen::Matrix3d W = s.R_WB.transpose() * dR;
    s.omega_B = Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) * 0.5;
    return s;
  }
};

// Planted feet: under the nominal stance, foot centres one foot radius above the ground z = 0.
inline std::array<Eigen::Vector3d, 4> planted_feet(const RobotModel& m, double height) {
  std::array<Eigen::Vector3d, 4> feet;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d p = foot_position_body(m.legs[i], m.legs[i].q_stand);
    feet[i] = Eigen::Vector3d(p.x(), p.y(), m.legs[i].foot_radius);
  }
  (void)height;
  return feet;
}

// Joint angles and rates for the feet to stay planted while the trunk moves (exact kinematics).
inline bool leg_joints(const LegParams& leg, const TrunkTruth& s, const Eigen::Vector3d& foot_W,
                       Eigen::Vector3d* q, Eigen::Vector3d* qd) {
  const Eigen::Vector3d p_B = s.R_WB.transpose() * (foot_W - s.p_W);
  if (!inverse_kinematics(leg, p_B - leg.hip_B, q)) return false;
  const Eigen::Matrix3d J = foot_jacobian(leg, *q);
  *qd = J.lu().solve(-s.R_WB.transpose() * s.v_W - s.omega_B.cross(p_B));
  return true;
}

}  // namespace cheetah::test
