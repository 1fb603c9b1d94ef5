// The actuator file and the leg-board / host-side parameters made from it (see actuator_config.h).
#include "apps/hw_bridge/actuator_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "config/config_reader.h"

namespace cheetah::hw {

namespace {

constexpr config::Raise kRaise = &config::raise_as<ModelError>;
const char* const kJointNames[kMotorsPerLeg] = {"abad", "hip", "knee"};

MotorSettings motor_settings(const config::Map& m, const MotorSettings& d) {
  MotorSettings s;
  s.p_max_rad = m.number("p_max", 1e-3, 1e4, d.p_max_rad);
  s.v_max_rad_s = m.number("v_max", 1e-3, 1e5, d.v_max_rad_s);
  s.kp_max = m.number("kp_max", 1e-6, 1e6, d.kp_max);
  s.kd_max = m.number("kd_max", 1e-6, 1e5, d.kd_max);
  s.i_max_A = m.number("i_max", 1e-3, 1e4, d.i_max_A);
  s.kt_Nm_per_A = m.number("kt", 1e-6, 1e3, d.kt_Nm_per_A);
  s.gear_ratio = m.number("gear_ratio", 1e-3, 1e4, d.gear_ratio);
  return s;
}

std::array<MotorMounting, kMotorsPerLeg> mounting(const config::Map& m) {
  std::array<MotorMounting, kMotorsPerLeg> out{};
  const Eigen::Vector3d sign = m.vec<3>("sign", -1, 1, Eigen::Vector3d::Ones());
  const Eigen::Vector3d offset = m.vec<3>("zero_offset", -1e3, 1e3, Eigen::Vector3d::Zero());
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    if (sign[j] != 1.0 && sign[j] != -1.0) m.fail("sign", "expected 1 or -1 for each of abad, hip, knee");
    out[j].sign = sign[j];
    out[j].zero_offset_rad = offset[j];
  }
  return out;
}

ActuatorConfig parse_document(const config::Document& doc, const RobotModel& model, const ActuatorOptions& opt) {
  ActuatorConfig c;
  c.source_file = doc.origin();
  const config::Map root = doc.root({"firmware", "gain_convention", "motors", "mounting", "emulator"});
  if (root.has("firmware") && mc_firmware_parse(root.text("firmware").c_str(), &c.firmware) != 0)
    root.fail("firmware", "expected v1 or v2");
  if (opt.firmware) c.firmware = *opt.firmware;
  mc_ranges published;
  mc_ranges_for_firmware(c.firmware, &published);
  c.reply_dlc = mc_reply_dlc_for_firmware(c.firmware);

  const std::string gains = root.text("gain_convention", "joint");
  if (gains == "joint") c.gains = GainConvention::kJoint;
  else if (gains == "motor") c.gains = GainConvention::kMotor;
  else root.fail("gain_convention", "expected joint or motor");

  const auto motors = root.optional_map("motors", {"abad", "hip", "knee"});
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    c.motor[j].v_max_rad_s = published.v_max;  // the generation's, unless the file sets it
    if (!motors) continue;
    if (const auto m =
            motors->optional_map(kJointNames[j], {"p_max", "v_max", "kp_max", "kd_max", "i_max", "kt", "gear_ratio"}))
      c.motor[j] = motor_settings(*m, c.motor[j]);
  }

  if (const auto mount = root.optional_map("mounting", {"FR", "FL", "BR", "BL"})) {
    for (const char* name : {"FR", "FL", "BR", "BL"}) {
      const auto leg = mount->optional_map(name, {"sign", "zero_offset"});
      if (!leg) continue;
      int index = -1;
      for (int l = 0; l < model.num_legs() && l < kMaxLegs; ++l)
        if (model.legs[l].name == name) index = l;
      if (index < 0) mount->fail(name, "the robot has no leg of that name");
      c.mount[index] = mounting(*leg);
    }
  }

  if (const auto emu = root.optional_map("emulator", {"torque_limit", "tau_ff_cutoff_hz", "watchdog_timeout_s"})) {
    const std::string lim = emu->text("torque_limit", "joint_limits");
    if (lim == "joint_limits") c.board_torque_limit = BoardTorqueLimit::kJointLimits;
    else if (lim == "current_limit") c.board_torque_limit = BoardTorqueLimit::kCurrentLimit;
    else emu->fail("torque_limit", "expected joint_limits or current_limit");
    c.tau_ff_cutoff_hz = emu->number("tau_ff_cutoff_hz", 0.0, 1e6, c.tau_ff_cutoff_hz);
    c.watchdog_timeout_s = emu->number("watchdog_timeout_s", 1e-4, 10.0, c.watchdog_timeout_s);
  }
  if (opt.reply_dlc != 0) c.reply_dlc = opt.reply_dlc;
  return c;
}

double output_ratio(const LegParams& leg, const ActuatorConfig& cfg, int j) {
  const double r = leg.gear_ratio[j] / cfg.motor[j].gear_ratio;
  if (!(r > 0.0) || !std::isfinite(r))
    throw std::invalid_argument("leg " + leg.name + " " + kJointNames[j] + ": joint gear over motor gear must be > 0");
  return r;
}

void check_leg_index(int leg_index) {
  if (leg_index < 0 || leg_index >= kMaxLegs) throw std::invalid_argument("actuators: leg index out of range");
}

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

}  // namespace

mc_ranges MotorSettings::ranges() const {
  mc_ranges r;
  mc_ranges_symmetric(static_cast<float>(p_max_rad), static_cast<float>(v_max_rad_s), static_cast<float>(kp_max),
                      static_cast<float>(kd_max), static_cast<float>(t_max_Nm()), &r);
  return r;
}

ActuatorConfig parse_actuator_config(const std::string& yaml_text, const std::string& origin, const RobotModel& model,
                                     const ActuatorOptions& opt) {
  return parse_document(config::Document::parse(yaml_text, origin, kRaise), model, opt);
}

ActuatorConfig load_actuator_config(const RobotModel& model, const ActuatorOptions& opt) {
  if (!model.actuator_file.empty())
    return parse_document(config::Document::load(model.actuator_file, kRaise), model, opt);
  ActuatorConfig c = parse_document(config::Document::parse("{}", "built-in actuators", kRaise), model, opt);
  c.source_file.clear();
  return c;
}

legboard_params legboard_params_for_leg(const LegParams& leg, int leg_index, const ActuatorConfig& cfg) {
  check_leg_index(leg_index);
  legboard_params p;
  legboard_params_default(&p);
  p.leg = leg_index;
  p.reply_dlc = cfg.reply_dlc;
  p.watchdog_timeout_s = cfg.watchdog_timeout_s;
  p.tau_ff_cutoff_hz = cfg.tau_ff_cutoff_hz;
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    legboard_motor_params& m = p.motor[j];
    const MotorSettings& s = cfg.motor[j];
    m.ranges = s.ranges();
    m.gear_ratio = leg.gear_ratio[j];
    m.output_ratio = output_ratio(leg, cfg, j);
    m.sign = cfg.mount[leg_index][j].sign;
    m.zero_offset_rad = cfg.mount[leg_index][j].zero_offset_rad;
    m.tau_max_joint_Nm = cfg.board_torque_limit == BoardTorqueLimit::kJointLimits ? leg.tau_max[j]
                                                                                  : s.t_max_Nm() * m.output_ratio;
    m.thermal.kt_Nm_per_A = s.kt_Nm_per_A;
  }
  char err[256];
  if (legboard_params_check(&p, err, sizeof err) != 0) throw std::invalid_argument(err);
  return p;
}

LegCanConfig leg_can_config_for_leg(const LegParams& leg, int leg_index, const ActuatorConfig& cfg) {
  check_leg_index(leg_index);
  LegCanConfig c;
  c.gains = cfg.gains;
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    c.ranges[j] = cfg.motor[j].ranges();
    c.output_ratio[j] = output_ratio(leg, cfg, j);
    c.sign[j] = cfg.mount[leg_index][j].sign;
    c.zero_offset_rad[j] = cfg.mount[leg_index][j].zero_offset_rad;
  }
  return c;
}

bool motor_protocol_carries(const LegParams& leg, int leg_index, const ActuatorConfig& cfg, std::string* why) {
  check_leg_index(leg_index);
  auto no = [&](int j, const std::string& what) {
    if (why) *why = "leg " + leg.name + " " + kJointNames[j] + ": " + what;
    return false;
  };
  for (int j = 0; j < kMotorsPerLeg; ++j) {
    const MotorSettings& s = cfg.motor[j];
    const MotorMounting& mt = cfg.mount[leg_index][j];
    const double r = output_ratio(leg, cfg, j);
    const double carried = s.t_max_Nm() * r;
    if (cfg.board_torque_limit == BoardTorqueLimit::kJointLimits && leg.tau_max[j] > carried * (1.0 + 1e-9))
      return no(j, "joint torque limit " + num(leg.tau_max[j]) + " N m is beyond the " + num(carried) +
                       " N m the motor's torque field carries (I_MAX KT GR times the linkage)");
    for (double q : {leg.q_min[j], leg.q_max[j]}) {
      const double q_frame = mt.sign * r * q + mt.zero_offset_rad;
      if (std::fabs(q_frame) > s.p_max_rad)
        return no(j, "joint angle " + num(q) + " rad is " + num(q_frame) + " rad in the frame, beyond the position field +-" +
                         num(s.p_max_rad) + " (check zero_offset)");
    }
    if (leg.qd_max[j] * r > s.v_max_rad_s * (1.0 + 1e-9))
      return no(j, "joint speed limit " + num(leg.qd_max[j]) + " rad/s is " + num(leg.qd_max[j] * r) +
                       " rad/s at the motor, beyond the velocity field +-" + num(s.v_max_rad_s));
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
