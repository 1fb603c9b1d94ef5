// Stage 3 of a balancing tick: each leg's reference for the leg controller, from its contact decision and
// its plan target.
//  - stance, or early contact (thesis Fig. 2-9: a swing foot that met the ground stops swinging into it and
//    is held like a stance foot, with the zero force the filter gives a scheduled swing leg): the ground
//    force, plus joint damping towards the motion of a foot that stays put;
//  - late contact: the foot reaches down for the ground from where it was when the contact was declared
//    late, with the swing gains and no force;
//  - swing: a Bezier from the lift-off point to the chosen footstep (world frame), expressed relative to the
//    moving body.  Footsteps are contact points; the trajectory is the foot sphere centre's.  A footstep is
//    kept min_foot_gap outboard of the foot of the leg across the body (left and right legs do not cross:
//    the simulator's legs collide, as a robot's do).
// No allocation.
#pragma once

#include <array>

#include "control/contact_stage.h"
#include "control/controller_config.h"
#include "control/solution_filter.h"
#include "estimation/state_estimator.h"
#include "gait/gait_scheduler.h"
#include "legctl/leg_controller.h"
#include "legctl/swing_trajectory.h"
#include "model/robot_model.h"

namespace cheetah::control {

class LegReferenceStage {
 public:
  LegReferenceStage(const RobotModel& model, const ControllerConfig& config) : model_(model), cfg_(config) {}

  // Every leg starts its next swing from where its foot is (entering a balancing mode).
  void reset() { was_stance_.fill(true); }
  // Leg i's reference; q is the leg's joint position.
  LegReference reference(int i, const ContactDecision& c, const LegTarget& target, const LegSchedule& ls,
                         const StateEstimate& est, const Eigen::Vector3d& q);

 private:
  LegReference swing_reference(const StateEstimate& est, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                               const Eigen::Vector3d& a_W) const;

  // The leg across the body at the same hip x (-1: none): its foot bounds this leg's footsteps.
  int partner(int i) const;
  Eigen::Vector3d keep_apart(int i, const Eigen::Vector3d& footstep_W, const StateEstimate& est) const;

  const RobotModel& model_;
  const ControllerConfig& cfg_;
  std::array<bool, kControlMaxLegs> was_stance_ = all_true();
  std::array<bool, kControlMaxLegs> seeking_{};                  // late contact: reaching down for the ground
  std::array<Eigen::Vector3d, kControlMaxLegs> seek_from_W_{};   // where the foot was when it began to
  std::array<SwingTrajectory, kControlMaxLegs> swing_{};

  static std::array<bool, kControlMaxLegs> all_true() {
    std::array<bool, kControlMaxLegs> a{};
    a.fill(true);
    return a;
  }
};

}  // namespace cheetah::control
