// The operator command, its heartbeat and the stop-and-stand fallback (see operator_link.h).
#include "apps/controller/operator_link.h"

#include <cmath>

namespace cheetah::ctrl_app {

control::OperatorInput to_operator_input(const operator_command_t& m) {
  control::OperatorInput in;
  in.v_des_B = Eigen::Vector2d(m.v_des_B[0], m.v_des_B[1]);
  in.yaw_rate_des = m.yaw_rate_des;
  in.body_height = m.body_height;
  in.gait = find_gait(m.gait);
  in.mode = static_cast<control::Mode>(m.mode);
  in.estop = m.estop;
  if (in.estop) in.mode = control::Mode::kDamping;
  return in;
}

OperatorLink::OperatorLink(double heartbeat_timeout_s) : timeout_s_(heartbeat_timeout_s) {}

void OperatorLink::on_message(const operator_command_t& m, double wall_s, double t_s) {
  ++stats_.messages;
  if (last_seq_ >= 0) {
    if (m.seq > last_seq_ + 1) stats_.seq_gaps += static_cast<uint64_t>(m.seq - last_seq_ - 1);
    if (m.seq <= last_seq_) ++stats_.seq_restarts;
  }
  last_seq_ = m.seq;
  last_ = to_operator_input(m);
  heard_ = true;
  last_wall_s_ = wall_s;
  last_t_s_ = t_s;
  lost_ = false;
}

control::OperatorInput OperatorLink::input(double wall_s, double t_s) {
  loss_edge_ = false;
  if (!heard_) return control::OperatorInput{};  // passive
  if (!heartbeat_lost(wall_s, t_s)) return last_;
  if (!lost_) {
    lost_ = true;
    loss_edge_ = true;
    ++stats_.heartbeat_losses;
  }
  control::OperatorInput stop = last_;
  stop.v_des_B.setZero();
  stop.yaw_rate_des = 0.0;
  stop.gait = find_gait("stand");
  using control::Mode;
  if (!stop.estop && (stop.mode == Mode::kStandUp || stop.mode == Mode::kStand || stop.mode == Mode::kLocomotion))
    stop.mode = Mode::kStand;
  return stop;
}

}  // namespace cheetah::ctrl_app
