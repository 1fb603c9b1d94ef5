// Shared helpers of the simulator tests.
#pragma once

#include <array>
#include <cmath>

#include "model/robot_model.h"
#include "sim_ode/joint_pd.h"
#include "sim_ode/simulator.h"

namespace cheetah {
namespace sim {
namespace testing {

inline const RobotModel& mini_cheetah() {
  static const RobotModel m = load_robot_model("config/robots/mini_cheetah.yaml");
  return m;
}

inline const RobotModel& cheetah3() {
  static const RobotModel m = load_robot_model("config/robots/cheetah3.yaml");
  return m;
}

// Joint-space inertia of one leg as the simulator builds it: the model's links plus N^2 I_rotor, with the
// knee's reflected rotor inertia carried by the shank body (docs/sim.md), so that beyond the model's
// diagonal term it also appears in the hip row and the hip-knee coupling.
inline Eigen::Matrix3d sim_leg_mass_matrix(const LegParams& leg, const Eigen::Vector3d& q) {
  Eigen::Matrix3d M = leg_mass_matrix(leg, q);
  const double r_knee = leg.gear_ratio[2] * leg.gear_ratio[2] * leg.rotor_inertia[2];
  M(1, 1) += r_knee;
  M(1, 2) += r_knee;
  M(2, 1) += r_knee;
  return M;
}

// Places the trunk box (a with_legs = false simulator) flat on a plane through the origin rising along +x at
// `angle` rad, `along_m` up the slope from the origin, and returns the unit vector pointing down the slope.
inline Eigen::Vector3d rest_trunk_on_slope(Simulator& sim, double angle, double along_m) {
  const double half = sim.model().trunk_size.z() / 2;
  const Eigen::Vector3d n(-std::sin(angle), 0, std::cos(angle)), up(std::cos(angle), 0, std::sin(angle));
  const Eigen::Quaterniond q(Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()));
  sim.set_configuration(along_m * up + n * (half - 1e-4), Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), {});
  return -up;
}

// Holds the nominal stance with joint PD plus the weight feed-forward for `steps` steps.
inline void hold_stance(Simulator& sim, int steps) {
  const JointPd pd(sim.model(), JointPdGains{120.0, 2.5});
  const std::array<double, 12> q_des = sim.stance_joint_angles(sim.model().nominal_body_height);
  const double weight = sim.total_mass_kg() * 9.81;
  const std::array<double, 12> ff = pd.gravity_feedforward(q_des, weight);
  double tau[12];
  for (int k = 0; k < steps; ++k) {
    pd.compute(sim.sensors().q, sim.sensors().qd, q_des, ff.data(), tau);
    if (sim.step(tau) != StepStatus::kOk) return;
  }
}

}  // namespace testing
}  // namespace sim
}  // namespace cheetah
