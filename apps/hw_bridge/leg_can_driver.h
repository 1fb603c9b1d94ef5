// Host side of one leg's CAN bus: three command frames out and three replies in per control tick, motor
// mode on start/stop, per-motor reply timeouts and stale-data detection.  Joint-side values in and out;
// the frames carry the motor's output side, with r the linkage after the actuator, s its sign, o its zero
// offset:  q_frame = s r q + o,  qd_frame = s r qd,  tau_frame = s tau / r,  and kp, kd divided by r^2
// (GainConvention::kJoint) or sent as they are (kMotor, MIT Cheetah-Software's convention).
#pragma once

#include <array>
#include <cstdint>
#include <string>

extern "C" {
#include "legboard/can_transport.h"
#include "legboard/mc_protocol.h"
}

namespace cheetah::hw {

constexpr int kMotorsPerLeg = MC_MOTORS_PER_LEG;

struct JointCommand {
  double q_des = 0.0;   // [rad]
  double qd_des = 0.0;  // [rad/s]
  double kp = 0.0;      // [N m/rad]
  double kd = 0.0;      // [N m s/rad]
  double tau_ff = 0.0;  // [N m]
};
using LegCommand = std::array<JointCommand, kMotorsPerLeg>;

struct MotorFeedback {
  double q = 0.0, qd = 0.0, tau = 0.0;  // joint side, from the last reply
  double last_reply_s = -1.0;            // host time of the last reply (-1: never)
  bool awaiting = false;                 // a command is out and unanswered
  bool timed_out = false;                // the last command got no reply within reply_timeout_s
  bool stale = true;                     // no reply within stale_after_s
  uint64_t replies = 0, timeouts = 0;
};

struct LegFeedback {
  std::array<MotorFeedback, kMotorsPerLeg> motor;
  bool valid = false;  // every motor fresh and answering
  uint64_t unexpected_frames = 0;  // frames that are not replies of motors 1..3
};

// How the kp and kd of a joint command reach the motor.
enum class GainConvention {
  kJoint,  // joint-side gains: kp / r^2, kd / r^2 (the joint gets the stiffness asked for)
  kMotor,  // motor-side gains, sent unscaled (MIT Cheetah-Software): the joint gets kp r^2
};

struct LegCanConfig {
  std::array<mc_ranges, kMotorsPerLeg> ranges = default_ranges();       // each motor's bus ranges
  std::array<double, kMotorsPerLeg> output_ratio{1.0, 1.0, 9.33 / 6.0};  // joint -> frame linkage
  std::array<double, kMotorsPerLeg> sign{1.0, 1.0, 1.0};
  std::array<double, kMotorsPerLeg> zero_offset_rad{0.0, 0.0, 0.0};     // frame position at joint 0
  GainConvention gains = GainConvention::kJoint;
  double reply_timeout_s = 0.002;  // a command unanswered this long counts as a timeout
  double stale_after_s = 0.010;    // data older than this is stale

  // The v2 firmware's published ranges for every motor.
  static std::array<mc_ranges, kMotorsPerLeg> default_ranges();
};

class LegCanDriver {
 public:
  // `bus` is not owned and must outlive the driver; it should filter the master id.
  LegCanDriver(can_transport* bus, const LegCanConfig& config);

  // FC / FD to motors 1..3; waits up to timeout for the three replies.  Returns true when all answered.
  // Entering sends a zero command (kp = kd = 0, no torque) at rest first: the firmware keeps the last
  // command it received, also at rest, and applies it in motor mode.
  bool enter_motor_mode(double now_s, int timeout_ms);
  bool exit_motor_mode(double now_s, int timeout_ms);
  bool set_zero(double now_s, int timeout_ms);

  // Packs and sends the three command frames.  Non-finite values are refused (nothing sent, false).
  bool send_command(const LegCommand& cmd, double now_s);
  // Reads replies until every awaited motor answered or timeout_ms passed; returns replies read.
  int receive(double now_s, int timeout_ms);
  // Flags timeouts and stale data as of now_s (receive calls it).
  void update_status(double now_s);

  const LegFeedback& feedback() const { return fb_; }
  const LegCanConfig& config() const { return cfg_; }
  const mc_ranges& ranges(int motor) const { return cfg_.ranges.at(motor); }
  const std::string& last_error() const { return error_; }

  // Joint <-> frame conversion of one motor (index 0..2).
  mc_command to_frame(int motor, const JointCommand& c) const;
  void from_frame(int motor, const mc_reply& r, double* q, double* qd, double* tau) const;

 private:
  bool special_all(uint8_t code, double now_s, int timeout_ms);
  bool send_frame(const mc_frame& f);
  bool awaiting_any() const;
  void handle(const struct can_frame& cf, double now_s);

  bool send_all(const mc_frame (&frames)[kMotorsPerLeg], double now_s);

  can_transport* bus_;
  LegCanConfig cfg_;
  LegFeedback fb_;
  std::array<double, kMotorsPerLeg> sent_at_s_{};
  std::string error_;
};

}  // namespace cheetah::hw
