// Leg-board and host-side parameters from a robot file (see actuator_config.h).
#include "apps/hw_bridge/actuator_config.h"

#include <algorithm>
#include <stdexcept>

namespace cheetah::hw {

namespace {
double actuator_gear(const LegParams& leg) {
  const double g = std::min({leg.gear_ratio[0], leg.gear_ratio[1], leg.gear_ratio[2]});
  if (!(g > 0.0)) throw std::invalid_argument("robot file: joints.gear_ratio must be > 0 (leg " + leg.name + ")");
  return g;
}
}  // namespace

legboard_params legboard_params_for_leg(const LegParams& leg, int leg_index, const ActuatorOptions& opt) {
  legboard_params p;
  legboard_params_default(&p);
  p.leg = leg_index;
  p.firmware = opt.firmware;
  p.reply_dlc = opt.reply_dlc;
  p.watchdog_timeout_s = opt.watchdog_timeout_s;
  p.tau_ff_cutoff_hz = opt.tau_ff_cutoff_hz;
  const double g_act = actuator_gear(leg);
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    p.motor[j].gear_ratio = leg.gear_ratio[j];
    p.motor[j].output_ratio = leg.gear_ratio[j] / g_act;
    p.motor[j].tau_max_joint_Nm = leg.tau_max[j];
  }
  char err[256];
  if (legboard_params_check(&p, err, sizeof err) != 0) throw std::invalid_argument(err);
  return p;
}

LegCanConfig leg_can_config_for_leg(const LegParams& leg, const ActuatorOptions& opt) {
  LegCanConfig c;
  c.firmware = opt.firmware;
  const double g_act = actuator_gear(leg);
  for (int j = 0; j < kMotorsPerLeg; ++j) c.output_ratio[j] = leg.gear_ratio[j] / g_act;
  return c;
}

bool motor_protocol_carries(const LegParams& leg, const ActuatorOptions& opt, std::string* why) {
  mc_ranges r;
  mc_ranges_for_firmware(opt.firmware, &r);
  const double g_act = actuator_gear(leg);
  static const char* const kJoint[3] = {"abad", "hip", "knee"};
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    const double carried = r.t_max * leg.gear_ratio[j] / g_act;
    if (leg.tau_max[j] > carried * (1.0 + 1e-9)) {
      if (why)
        *why = "leg " + leg.name + " " + kJoint[j] + ": joint torque limit " + std::to_string(leg.tau_max[j]) +
               " N m is beyond the " + std::to_string(carried) + " N m the motor protocol carries";
      return false;
    }
  }
  return true;
}

int leg_index_from_name(const std::string& name) {
  static const char* const kNames[4] = {"FR", "FL", "BR", "BL"};
  for (int i = 0; i < 4; ++i)
    if (name == kNames[i]) return i;
  return -1;
}

const char* leg_name(int i) {
  static const char* const kNames[4] = {"FR", "FL", "BR", "BL"};
  return (i >= 0 && i < 4) ? kNames[i] : "?";
}

}  // namespace cheetah::hw
