// Builds the RPC problem (thesis 3.3, Appendix B data) from the estimated state, the operator command, the
// gait phases and the foot positions: adaptive segmentation (Algorithm 1), the regularization references of
// the heuristics (Appendix C) evaluated once at the start of the solve, the weights and the physics.
//
// Footstep references are carried in the WORLD frame: a foot planted now keeps its current position; a foot
// that will touch down later gets the heuristic footstep computed for its touchdown time and keeps it
// through that stance (so the reference never drags the body back towards planted feet).  In swing the
// reference is the upcoming touchdown point.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "gait/gait_table.h"
#include "heuristics/heuristic_params.h"
#include "model/robot_model.h"
#include "rpc/rpc_config.h"
#include "rpc/rpc_problem.h"
#include "rpc/segmentation.h"

namespace cheetah::rpc {

// Heuristic parameters learned on line (control/heuristic_adaptation.h, thesis 4.34) that replace the heuristics
// file's for one solve, each only while its flag is set.  Whether the heuristic acts at all is still
// HeuristicParams::enabled.  Carried by value in the command, so the solver thread never reads the control
// thread's learning state.
struct LearnedHeuristics {
  bool pitch = false;                                // orientation compensation's pitch (4.12): a1[1], a0[1]
  double pitch_a1 = 0.0, pitch_a0 = 0.0;             // [rad s/m], [rad]
  bool stepping = false;                             // translational stepping (4.23), x and y
  Eigen::Vector2d step_a1 = Eigen::Vector2d::Zero(); // [s]
  Eigen::Vector2d step_a0 = Eigen::Vector2d::Zero(); // [m]
};

// The operator's command.
struct RpcCommand {
  Eigen::Vector3d v_des_B = Eigen::Vector3d::Zero();  // desired CoM velocity, heading frame (x fwd, y left) [m/s]
  double yaw_rate_des = 0.0;                          // [rad/s]
  double height_des = 0.29;                           // CoM height above the ground [m]
  // Position hold: with a zero velocity and yaw-rate command, the reference keeps the CoM over this point
  // (world x, y) instead of where it is now, so a disturbed robot steps back rather than drifting.
  bool hold_position = false;
  Eigen::Vector2d p_hold_W = Eigen::Vector2d::Zero();
  // The translational stepping heuristic's a1 times this: the stance time in force over the gait's own, for
  // which a1 was set (a1 = T_stance / 2); the period adaptation (2.27) shortens the stance at speed.
  double step_scale = 1.0;
  LearnedHeuristics learned;  // none by default: the file's parameters
};

struct RpcBuildInput {
  StateVec x = StateVec::Zero();            // (delay-compensated) state [p_W, rpy, pdot_W, rpy rates]
  const GaitDef* gait = nullptr;            // the scheduled gait (Table 6.1)
  std::vector<double> leg_phase;            // [leg] phase at the start of the horizon, in [0, 1)
  std::vector<Eigen::Vector3d> p_foot_W;    // [leg] current foot positions [m]
  std::vector<uint8_t> foot_in_contact;     // [leg] optional: feet on the ground now (default: scheduled stance)
  // [leg] optional: late contact (thesis Fig. 2-9): scheduled in stance, but the foot has not found the
  // ground.  No force in the first segment; the schedule's later stance segments are kept.
  std::vector<uint8_t> foot_late;
  RpcCommand command;
  double ground_z = 0.0;                    // [m]
};

// Everything the builder needs that does not change between solves.
struct RpcBuilderContext {
  RpcConfig config;
  HeuristicParams heuristics;
  RpcPhysics physics;   // mass, inertia, hips from the robot model; constraint values from the config
};

// Creates the context from the robot model, the RPC config and the heuristic parameters.
RpcBuilderContext make_builder_context(const RobotModel& robot, const RpcConfig& config,
                                       const HeuristicParams& heuristics);

// Builds the problem.  Throws std::invalid_argument naming the field on inconsistent or non-finite input.
RpcProblem build_rpc_problem(const RpcBuilderContext& ctx, const RpcBuildInput& in, Segmentation* seg_out = nullptr);
void build_rpc_problem(const RpcBuilderContext& ctx, const RpcBuildInput& in, RpcProblem* out,
                       Segmentation* seg_out = nullptr);

// ---- heuristic references, also used as the fallback command in the control thread (no allocation) ----
// The cost's state reference at time t: reference_state() with its horizontal velocity going from the
// current one (x0) to the command as exp(-t / tau), and the position integrating that; only the part of
// the velocity error beyond `deadband` (per axis) is blended, so ordinary tracking errors keep the command.  With the command
// from the first segment on, a pushed robot (or one entering a trot at speed) was asked to brake at once;
// on a trot's diagonal pair the braking pitch moment comes with a roll moment.  tau = 0: reference_state().
StateVec velocity_blended_reference(const StateVec& x_ref, const StateVec& x0, const Eigen::Vector3d& v_cmd_W,
                                    double t, double tau, double deadband = 0.0);
// The desired state t seconds after the start, integrating the command from x0 (constant yaw rate) with the
// height heuristic and, for stepping gaits, the orientation heuristics (stand: level); overall gait phase
// phi0_start advances at 1 / T_P.
StateVec reference_state(const RpcBuilderContext& ctx, const StateVec& x0, const RpcCommand& cmd,
                         const GaitDef* gait, double phi0_start, double t);
// Heuristic touchdown point (world) of `leg` for a touchdown at reference state x_td, with the capture-point
// correction for the velocity error of the current state x_now; step_scale multiplies the translational
// stepping term (RpcCommand::step_scale), whose a1, a0 are `learned`'s where it says so.
Eigen::Vector3d heuristic_footstep_W(const RpcBuilderContext& ctx, int leg, const StateVec& x_td,
                                     const StateVec& x_now, const StateVec& x_ref_now, double ground_z,
                                     double step_scale = 1.0, const LearnedHeuristics* learned = nullptr);
// Heuristic stance force (world) of one of `num_stance` stance feet at reference state x (impulse scaling
// with the gait's factor xi, plus its share of the centripetal force).  Zero for num_stance = 0.
Eigen::Vector3d heuristic_force_W(const RpcBuilderContext& ctx, const StateVec& x_ref, double xi, int num_stance);

// An initial guess made of the references themselves: x = x_ref, r = p_foot_ref - p, f = f_ref.
void heuristic_guess(const RpcProblem& problem, RpcSolution* guess);

}  // namespace cheetah::rpc
