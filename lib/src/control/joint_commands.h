// Joint commands for the motor boards, per joint: tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff.  The one
// struct of them: the controller writes it, the host side of the CAN path (apps/hw_bridge) sends it.
#pragma once

#include <array>

namespace cheetah::control {

constexpr int kNumJoints = 12;  // index 3*leg + joint, legs FR FL BR BL, joints abad hip knee

struct JointCommands {
  std::array<double, kNumJoints> q_des{}, qd_des{}, kp{}, kd{}, tau_ff{};
};

}  // namespace cheetah::control
