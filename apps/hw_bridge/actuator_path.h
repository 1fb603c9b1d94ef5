// The actuator path of the in-process runner: leg commands -> CAN frames -> the leg-board firmware over
// in-memory buses -> joint torques for the simulator; shaft state back into the boards -> replies -> joint
// data for the controller.  The same frames, quantization and board code as the multi-process mode.
// With `ideal` set, the path is bypassed: tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff clamped at the
// joint limit, and the joint data are the exact shaft state.
//
// Per control tick:   path.command(cmds, t)          (after the controller ran)
// per physics step:   path.actuate(q, qd, dt, tau)   (before the simulator integrates tau)
// then:               path.joint_data()              (what the controller sees next tick)
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "apps/hw_bridge/actuator_config.h"
#include "apps/hw_bridge/leg_can_driver.h"
#include "control/joint_commands.h"
#include "model/robot_model.h"

namespace cheetah::hw {

constexpr int kMaxJoints = 12;

// The controller's joint commands (one struct on both sides of the CAN path).
using JointCommands12 = control::JointCommands;

struct JointData12 {
  std::array<double, kMaxJoints> q{}, qd{}, tau{};
  std::array<bool, 4> valid{};  // per leg: fresh replies from all three motors (always true when ideal)
};

struct ActuatorPathOptions {
  bool ideal = false;
  ActuatorOptions actuators;
};

class ActuatorPath {
 public:
  // Four legs of the model (throws std::invalid_argument on a bad model or options).
  ActuatorPath(const RobotModel& model, const ActuatorPathOptions& opt);
  ~ActuatorPath();
  ActuatorPath(const ActuatorPath&) = delete;
  ActuatorPath& operator=(const ActuatorPath&) = delete;

  // Motor mode on / off for all motors (the boards answer during the next actuate()).
  void start(double t_s);
  void stop(double t_s);
  // Controller -> frames.  Non-finite commands are refused (the previous command stays; returns false).
  bool command(const JointCommands12& cmd, double t_s);
  // Simulator shaft state -> boards tick -> joint torques [N m] (never NaN); replies are read here.
  void actuate(const std::array<double, kMaxJoints>& q, const std::array<double, kMaxJoints>& qd, double dt,
               std::array<double, kMaxJoints>* tau);
  const JointData12& joint_data() const { return data_; }

  bool ideal() const { return opt_.ideal; }
  int num_legs() const { return num_legs_; }
  // Board diagnostics (mode, winding temperature, counters); zeros when ideal.
  legboard_status board_status(int leg) const;
  const LegFeedback& host_feedback(int leg) const;

 private:
  void release();

  ActuatorPathOptions opt_;
  int num_legs_ = 0;
  double t_s_ = 0.0;
  std::array<double, kMaxJoints> tau_max_{};
  JointCommands12 ideal_cmd_;
  JointData12 data_;
  can_mem_hub* hub_ = nullptr;
  std::vector<can_transport*> board_bus_, host_bus_;
  std::vector<legboard*> boards_;
  std::vector<std::unique_ptr<LegCanDriver>> hosts_;
};

}  // namespace cheetah::hw
