// Leg-board and host-side parameters from a robot file: gear ratios and joint torque limits of
// config/robots/*.yaml; the output linkage of each joint is its gear over the smallest gear of the leg
// (the actuator's own planetary stage, 6:1 on the Mini Cheetah).
#pragma once

#include <string>

#include "apps/hw_bridge/leg_can_driver.h"
#include "model/robot_model.h"

extern "C" {
#include "legboard/legboard.h"
}

namespace cheetah::hw {

struct ActuatorOptions {
  mc_firmware firmware = MC_FIRMWARE_V2;
  int reply_dlc = MC_REPLY_DLC;
  double watchdog_timeout_s = 0.025;
  double tau_ff_cutoff_hz = 500.0;
};

// Throws std::invalid_argument naming the bad value.
legboard_params legboard_params_for_leg(const LegParams& leg, int leg_index, const ActuatorOptions& opt);
LegCanConfig leg_can_config_for_leg(const LegParams& leg, const ActuatorOptions& opt);

// Whether the motor protocol's torque field (t_max of the firmware's ranges, times each joint's output
// linkage) carries the leg's joint torque limits.  The Mini Cheetah protocol does not carry Cheetah 3's
// 230 N m joints.  On false, *why (if given) names the joint and both numbers.
bool motor_protocol_carries(const LegParams& leg, const ActuatorOptions& opt, std::string* why = nullptr);
// "FR" "FL" "BR" "BL" -> 0..3, else -1.
int leg_index_from_name(const std::string& name);
const char* leg_name(int leg_index);

}  // namespace cheetah::hw
