// Shared helpers of the simulator tests.
#pragma once

#include <array>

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
