#include "sim_ode/joint_pd.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cheetah {
namespace sim {

JointPd::JointPd(const RobotModel& model, const JointPdGains& gains) : model_(model), gains_(gains) {
  if (!(std::isfinite(gains.kp_N_m_per_rad) && gains.kp_N_m_per_rad >= 0 &&
        std::isfinite(gains.kd_N_m_s_per_rad) && gains.kd_N_m_s_per_rad >= 0))
    throw std::invalid_argument("joint PD: gains must be finite and non-negative");
}

bool JointPd::compute(const std::array<double, 12>& q, const std::array<double, 12>& qd,
                      const std::array<double, 12>& q_des, const double* tau_ff, double tau_out[12]) const {
  const int n = 3 * std::min(4, model_.num_legs());
  for (int i = 0; i < 12; ++i) tau_out[i] = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ff = tau_ff ? tau_ff[i] : 0.0;
    if (!std::isfinite(q[i]) || !std::isfinite(qd[i]) || !std::isfinite(q_des[i]) || !std::isfinite(ff)) {
      for (int k = 0; k < 12; ++k) tau_out[k] = 0.0;
      return false;
    }
    const double lim = model_.legs[i / 3].tau_max[i % 3];
    const double t = gains_.kp_N_m_per_rad * (q_des[i] - q[i]) - gains_.kd_N_m_s_per_rad * qd[i] + ff;
    tau_out[i] = std::clamp(t, -lim, lim);
  }
  return true;
}

std::array<double, 12> JointPd::gravity_feedforward(const std::array<double, 12>& q, double weight_N) const {
  std::array<double, 12> tau{};
  const int legs = std::min(4, model_.num_legs());
  if (legs == 0) return tau;
  const Eigen::Vector3d f_on_foot(0, 0, weight_N / legs);  // ground reaction on each foot
  for (int l = 0; l < legs; ++l) {
    const Eigen::Matrix3d J = foot_jacobian(model_.legs[l], Eigen::Vector3d(q[3 * l], q[3 * l + 1], q[3 * l + 2]));
    const Eigen::Vector3d t = -J.transpose() * f_on_foot;
    for (int j = 0; j < 3; ++j) tau[3 * l + j] = t[j];
  }
  return tau;
}

}  // namespace sim
}  // namespace cheetah
