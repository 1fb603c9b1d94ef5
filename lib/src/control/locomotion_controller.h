// The locomotion controller of thesis Fig. 2-5 / 3-1 as one object, ticked at 1 kHz:
//   estimation (orientation, contact fusion, Kalman filter) -> gait scheduler (with the stand <-> trot
//   push-recovery switch) -> RPC request / poll through an RpcScheduler -> asynchronous solution filter
//   (heuristic fallback per leg) -> leg control (stance J^T f, swing trajectories) -> joint commands.
// Modes (operator_command_t MODE_*): passive, stand-up, stand, locomotion, damping (safe stop).
// Safety: non-finite inputs, stale legs, excessive tilt and e-stop lead to damping; outputs are clamped at
// the torque limits and are never NaN.  No allocation in step() after construction (the threaded RPC
// scheduler copies fixed-size requests; the simulated-latency one solves in place).
#pragma once

#include <array>
#include <memory>
#include <string>

#include <Eigen/Dense>

#include "control/controller_config.h"
#include "control/rpc_scheduler.h"
#include "estimation/state_estimator.h"
#include "gait/gait_scheduler.h"
#include "heuristics/heuristic_params.h"
#include "legctl/leg_controller.h"
#include "legctl/swing_trajectory.h"
#include "model/robot_model.h"
#include "rpc/gait_switch_policy.h"
#include "rpc/problem_builder.h"
#include "rpc/solution_filter.h"

namespace cheetah::control {

enum class Mode : int8_t { kPassive = 0, kStandUp = 1, kStand = 2, kLocomotion = 3, kDamping = 4 };
const char* mode_name(Mode m);

struct OperatorInput {
  Eigen::Vector2d v_des_B = Eigen::Vector2d::Zero();  // forward, left [m/s]
  double yaw_rate_des = 0.0;                          // [rad/s]
  double body_height = 0.0;                           // [m]; 0 = the robot's nominal
  const GaitDef* gait = nullptr;                      // nullptr = trot
  Mode mode = Mode::kPassive;
  bool estop = false;
};

struct SensorInput {
  double t = 0.0;                                          // controller clock [s]
  Eigen::Vector3d accel_B = Eigen::Vector3d(0, 0, 9.81);   // specific force [m/s^2]
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();        // [rad/s]
  Eigen::Quaterniond quat_WB = Eigen::Quaterniond::Identity();  // the IMU's own orientation
  std::array<double, 12> q{}, qd{}, tau{};                 // joint data 3*leg + joint
  std::array<bool, 4> leg_valid{{true, true, true, true}}; // fresh data from each leg's motors
};

struct JointCommands {
  std::array<double, 12> q_des{}, qd_des{}, kp{}, kd{}, tau_ff{};
};

struct ControllerTelemetry {
  Mode mode = Mode::kPassive;
  const GaitDef* gait = nullptr;
  bool fallback = false;                  // at least one stance leg ran on the heuristics this tick
  bool recovering = false;                // push-recovery stepping active
  bool tracking = false;                  // the plan-tracking feedback corrected the stance forces this tick
  Eigen::Vector2d v_cmd_B = Eigen::Vector2d::Zero();  // ramped command in force
  double yaw_rate_cmd = 0.0;
  std::array<rpc::LegCommand, 4> leg{};   // force / footstep chosen per leg
  std::array<bool, 4> scheduled_stance{};
  const rpc::RpcPlan* plan = nullptr;     // newest plan (may be nullptr)
  bool new_plan = false;                  // it arrived this tick
  uint64_t ticks = 0, fallback_ticks = 0, nonfinite_inputs = 0, stale_leg_events = 0;
  std::string message;                    // last notable event
};

// Builds the RPC solver thread for a robot (the caller wraps it in a scheduler).  simulated_time: solve times
// are measured on the solving thread's CPU clock and IPOPT gets no time limit of its own (the simulated-latency
// scheduler drops late plans in simulated time).  fixed_latency_s >= 0: the delay compensation predicts by
// exactly that (a forced latency), which makes a simulated run deterministic.
std::unique_ptr<rpc::RpcSolverThread> make_rpc_solver(const RobotModel& model, const rpc::RpcConfig& rpc_config,
                                                      const HeuristicParams& heuristics, bool start_thread,
                                                      double body_scale = 1.0, bool simulated_time = false,
                                                      double fixed_latency_s = -1.0);

class LocomotionController {
 public:
  // The model must outlive the controller.  Throws std::invalid_argument for a model without four legs.
  LocomotionController(const RobotModel& model, const ControllerConfig& config, const rpc::RpcConfig& rpc_config,
                       const HeuristicParams& heuristics, std::unique_ptr<RpcScheduler> scheduler);
  ~LocomotionController();

  // One control tick.  Always writes a safe, finite command.  Returns false when the tick had to fall back
  // to damping because of bad input (message in telemetry().message).
  bool step(const SensorInput& in, const OperatorInput& cmd, JointCommands* out);

  const ControllerTelemetry& telemetry() const { return tel_; }
  const StateEstimate& estimate() const { return estimator_.estimate(); }
  const GaitScheduler& gait_scheduler() const { return gait_; }
  RpcScheduler& rpc() { return *rpc_; }
  const ControllerConfig& config() const { return cfg_; }

 private:
  void enter(Mode m, const SensorInput& in);
  void passive(JointCommands* out) const;
  void damping(JointCommands* out) const;
  void stand_up(const SensorInput& in, JointCommands* out);
  void balance(const SensorInput& in, const OperatorInput& cmd, double dt, JointCommands* out);
  void update_position_hold(const StateEstimate& est, double dt, rpc::RpcCommand* rcmd);
  LegReference swing_reference(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W, const Eigen::Vector3d& a_W) const;
  void ramp_command(const OperatorInput& cmd, double dt);
  void finalize(const SensorInput& in, JointCommands* out);
  rpc::StateVec state_vector() const;
  // Leg i's foot as the NLP sees it: the contact point under the estimated foot sphere centre.
  Eigen::Vector3d contact_point_W(int i) const;

  const RobotModel& model_;
  ControllerConfig cfg_;
  rpc::RpcBuilderContext ctx_;
  std::unique_ptr<RpcScheduler> rpc_;
  StateEstimator estimator_;
  GaitScheduler gait_;
  rpc::GaitSwitchPolicy switch_policy_;
  rpc::SolutionFilter filter_;
  ControllerTelemetry tel_;

  Mode mode_ = Mode::kPassive;
  double t_prev_ = -1.0, t_mode_ = 0.0;
  bool airborne_seen_ = false;  // stand-up: free fall seen (under 0.3 g for 20 ms): a landing ends it
  double low_g_since_ = -1.0;   // time the specific force went under 0.3 g (-1: it is not)
  bool estimator_started_ = false;
  std::array<double, 12> q_mode_start_{}, q_stand_{};
  std::array<double, 4> t_leg_valid_{};
  std::array<bool, 4> was_stance_{{true, true, true, true}};
  // Estimated contact so far in the current stance [s]; 10 ms of it is a touchdown (none yet: no stance).
  std::array<double, 4> contact_time_s_{{1.0, 1.0, 1.0, 1.0}};
  bool hold_set_ = false;                          // p_hold_W_ is the anchor of the current rest command
  Eigen::Vector2d p_hold_W_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d hold_speed_W_ = Eigen::Vector2d::Zero();  // low-passed CoM velocity for the hold's gate
  std::array<bool, 4> seeking_{};                  // late contact: reaching down for the ground
  std::array<Eigen::Vector3d, 4> seek_from_W_{};   // where the foot was when it began to
  LegController legs_;
  std::array<SwingTrajectory, 4> swing_{};
  double height_des_ = 0.0;
  const GaitDef* current_gait_ = nullptr;
};

}  // namespace cheetah::control
