// Joint-space PD with feed-forward, for stand tests and leg tests against the simulator:
//   tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff, clamped at each joint's tau_max.
#pragma once

#include <array>

#include "model/robot_model.h"

namespace cheetah {
namespace sim {

struct JointPdGains {
  double kp_N_m_per_rad = 80.0;
  double kd_N_m_s_per_rad = 2.0;
};

class JointPd {
 public:
  // Throws std::invalid_argument for negative or non-finite gains.
  JointPd(const RobotModel& model, const JointPdGains& gains);

  // tau_out[3*leg+joint]; tau_ff may be null.  Returns false (tau_out zeroed) if any input is non-finite.
  bool compute(const std::array<double, 12>& q, const std::array<double, 12>& qd,
               const std::array<double, 12>& q_des, const double* tau_ff, double tau_out[12]) const;

  // Feed-forward that carries `weight_N` shared equally by the legs' feet (vertical, body z): -J^T f.
  std::array<double, 12> gravity_feedforward(const std::array<double, 12>& q, double weight_N) const;

 private:
  const RobotModel& model_;
  JointPdGains gains_;
};

}  // namespace sim
}  // namespace cheetah
