// The operator command as the controller uses it: the last valid OPERATOR_CMD, its heartbeat, and what to
// do without one.
//  - Before the first message: passive (the robot is not touched).
//  - Heartbeat lost (no message for heartbeat_timeout_s on both the wall clock and the controller's clock):
//    stop and stand -
//    zero velocity, gait stand, mode stand when the robot was standing up, standing or walking; passive and
//    damping stay as they were, and an e-stop stays an e-stop.
//  - E-stop in a message: damping (the locomotion controller leaves damping only on an explicit stand-up).
// Both clocks must pass the timeout: in realtime they are the same clock; in lockstep the controller's clock
// is the simulator's, and a host too loaded to run the operator for 0.5 s has not advanced the simulation by
// 0.5 s either (nothing moved without the operator seeing it), while a dead operator still trips it.
// Sequence numbers are watched: gaps (lost datagrams) and restarts (a new operator) are counted.
#pragma once

#include <cstdint>
#include <string>

#include "cheetah/operator_command_t.hpp"
#include "control/locomotion_controller.h"

namespace cheetah::ctrl_app {

struct OperatorLinkStats {
  uint64_t messages = 0;
  uint64_t seq_gaps = 0;       // messages missing between two received ones
  uint64_t seq_restarts = 0;   // sequence number went back (operator restarted)
  uint64_t heartbeat_losses = 0;
};

class OperatorLink {
 public:
  explicit OperatorLink(double heartbeat_timeout_s = 0.5);

  // A message that passed validation (apps/common/lcm_validate.h), received at wall_s, controller time t_s.
  void on_message(const operator_command_t& m, double wall_s, double t_s);
  // The command in force at wall_s, controller time t_s.
  control::OperatorInput input(double wall_s, double t_s);

  bool heard() const { return heard_; }
  bool heartbeat_lost(double wall_s, double t_s) const {
    return heard_ && wall_s - last_wall_s_ > timeout_s_ && t_s - last_t_s_ > timeout_s_;
  }
  double age_s(double wall_s) const { return heard_ ? wall_s - last_wall_s_ : -1.0; }
  const OperatorLinkStats& stats() const { return stats_; }
  // Set by input() when the heartbeat was lost since the previous call (for a one-time message).
  bool loss_just_detected() const { return loss_edge_; }

 private:
  double timeout_s_;
  bool heard_ = false, lost_ = false, loss_edge_ = false;
  double last_wall_s_ = 0.0, last_t_s_ = 0.0;
  int64_t last_seq_ = -1;
  control::OperatorInput last_;
  OperatorLinkStats stats_;
};

// operator_command_t -> OperatorInput (gait by name; unknown names give the trot).
control::OperatorInput to_operator_input(const operator_command_t& m);

}  // namespace cheetah::ctrl_app
