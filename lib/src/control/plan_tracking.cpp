#include "control/plan_tracking.h"

namespace cheetah::control {

bool track_plan(const rpc::RpcPlan& plan, double t, const rpc::StateVec& x_hat, const rpc::RpcPhysics& physics,
                const PlanTrackingGains& g, int num_legs, const uint8_t* stance, const Eigen::Vector3d* p_foot_W,
                Eigen::Vector3d* f_W) {
  rpc::StateVec xp;
  // Before the plan's knot 0 (its solve was faster than the predicted delay) the plan has no trajectory to
  // track: knot 0 is a prediction of a state still ahead, and pulling towards it leads the robot.
  if (!g.enabled() || t < plan.t_start || !plan.state_at(t - plan.t_start, &xp)) return false;
  return track_state(xp, x_hat, physics, g, num_legs, stance, p_foot_W, f_W);
}

bool track_state(const rpc::StateVec& xp, const rpc::StateVec& x_hat, const rpc::RpcPhysics& physics,
                 const PlanTrackingGains& g, int num_legs, const uint8_t* stance, const Eigen::Vector3d* p_foot_W,
                 Eigen::Vector3d* f_W) {
  return rpc::add_tracking_feedback(xp, x_hat, physics, g, num_legs, stance, p_foot_W, f_W);
}

}  // namespace cheetah::control
