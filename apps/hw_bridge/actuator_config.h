// The actuators of a robot as its motor controllers are configured and mounted: the actuator file that the
// robot file names (`actuators:` in config/robots/*.yaml, e.g. config/actuators/mini_cheetah.yaml), read by
// the CAN host side and the leg boards alike, so both ends take the bus ranges, signs and offsets from one
// place.  What it holds (docs/can.md, "Bring-up on a real robot"):
//  - per joint (abad, hip, knee; every leg alike) the motor controller's settings: the bus ranges of
//    position, velocity, kp and kd, and I_MAX, KT and GR, whose product is the torque field's range (the
//    firmware's T_MAX) and its current limit;
//  - the firmware generation (v1: 6-byte reply; v2: 7-byte reply with the headroom byte) and its reply length;
//  - per leg and joint the motor's sign and zero offset;
//  - the gain convention: `joint` (kp, kd are joint-side gains, divided by the linkage ratio squared on the
//    way to the motor: physically the stiffness asked for) or `motor` (sent as they are, as MIT's
//    Cheetah-Software does: the knee then gets ratio^2 = 2.42 times the stiffness at the joint);
//  - the leg-board emulator's choices where it may differ from the firmware (torque clamp, feed-forward filter).
// A robot file without `actuators` gets the compiled-in values below (the Mini Cheetah's).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "apps/hw_bridge/leg_can_driver.h"
#include "model/robot_model.h"

extern "C" {
#include "legboard/legboard.h"
}

namespace cheetah::hw {

constexpr int kMaxLegs = 4;

// One motor controller's settings (its flash): the frame ranges and the current limit.
struct MotorSettings {
  double p_max_rad = 12.5;           // position field +-p_max (output side) [rad]
  double v_max_rad_s = 65.0;         // velocity field +-v_max [rad/s] (the file's fallback: the generation's)
  double kp_max = 500.0;             // kp field 0 .. kp_max [N m/rad]
  double kd_max = 5.0;               // kd field 0 .. kd_max [N m s/rad]
  double i_max_A = 37.5;             // current limit I_MAX [A]
  double kt_Nm_per_A = 0.08;         // motor torque constant KT (rotor side) [N m/A]
  double gear_ratio = 6.0;           // the actuator's own gear GR (rotor -> output)
  // Torque field +-t_max and the firmware's torque limit at the output: I_MAX KT GR [N m].
  double t_max_Nm() const { return i_max_A * kt_Nm_per_A * gear_ratio; }
  mc_ranges ranges() const;
};

struct MotorMounting {
  double sign = 1.0;             // +1 / -1: frame direction against the joint's
  double zero_offset_rad = 0.0;  // frame position (output side) with the joint at 0 [rad]
};

// Where the leg-board emulator clamps its torque.
enum class BoardTorqueLimit {
  kJointLimits,   // the robot file's joints.tau_max (17 / 17 / 26 N m): what the shipped results were made with
  kCurrentLimit,  // the firmware's: I_MAX KT GR at the actuator output (18 N m; 28 N m at the knee joint)
};

struct ActuatorConfig {
  std::string source_file;  // "" for the compiled-in values
  mc_firmware firmware = MC_FIRMWARE_V2;
  int reply_dlc = MC_REPLY_DLC_EXT;  // the generation's unless overridden
  GainConvention gains = GainConvention::kJoint;
  std::array<MotorSettings, kMotorsPerLeg> motor{};                       // abad, hip, knee
  std::array<std::array<MotorMounting, kMotorsPerLeg>, kMaxLegs> mount{};  // per leg in robot-file order
  // The leg-board emulator (ignored by real motors).
  BoardTorqueLimit board_torque_limit = BoardTorqueLimit::kJointLimits;
  double tau_ff_cutoff_hz = 500.0;    // feed-forward low-pass (the firmware's is about 670 Hz)
  double watchdog_timeout_s = 0.025;  // no command this long zeroes it
};

// Command-line overrides of the file (--firmware, --reply-dlc).
struct ActuatorOptions {
  std::optional<mc_firmware> firmware;  // also moves the velocity range the file leaves to the generation
  int reply_dlc = 0;                    // 0: the generation's
};

// The actuator file the robot file names (compiled-in values when it names none), with the overrides.
// Throws ModelError naming the file, line and key on a bad or unknown key.
ActuatorConfig load_actuator_config(const RobotModel& model, const ActuatorOptions& opt = {});
// The same from YAML text (`origin` names it in errors); `model` gives the leg names for `mounting`.
ActuatorConfig parse_actuator_config(const std::string& yaml_text, const std::string& origin, const RobotModel& model,
                                     const ActuatorOptions& opt = {});

// Throws std::invalid_argument naming the bad value.
legboard_params legboard_params_for_leg(const LegParams& leg, int leg_index, const ActuatorConfig& cfg);
LegCanConfig leg_can_config_for_leg(const LegParams& leg, int leg_index, const ActuatorConfig& cfg);

// Whether the motors' ranges carry the leg: the board's torque clamp within the torque field, the joint's
// position range (through sign, offset and linkage) within the position field, its speed limit within the
// velocity field.  The Mini Cheetah protocol does not carry Cheetah 3's 230 N m joints.  On false, *why (if
// given) names the joint and the numbers.
bool motor_protocol_carries(const LegParams& leg, int leg_index, const ActuatorConfig& cfg, std::string* why = nullptr);
// "FR" "FL" "BR" "BL" -> 0..3, else -1.
int leg_index_from_name(const std::string& name);
const char* leg_name(int leg_index);

}  // namespace cheetah::hw
