// The locomotion controller of thesis Fig. 2-5 / 3-1 as one object, ticked at 1 kHz.  A tick is:
//   estimation (orientation, contact fusion, Kalman filter) -> mode logic -> gait scheduler (with the
//   stand <-> trot push-recovery switch) -> and, when balancing, four named stages:
//     contacts   (control/contact_stage.h)    which legs carry force now (schedule, late/early contact)
//     plan       (control/plan_executor.h)    RPC request -> poll -> heuristic fallback -> filter -> tracking
//     references (control/leg_references.h)  stance force / swing trajectory / late-contact reach per leg
//     legs       (legctl/leg_controller.h)    joint commands (stance J^T f, swing impedance)
// After the legs, the adaptation laws (control/heuristic_adaptation.h) learn heuristic parameters over whole
// gait cycles; the next requests carry them (rpc::RpcCommand::learned).
// Modes (operator_command_t MODE_*): passive, stand-up, stand, locomotion, damping (safe stop).
// Safety: non-finite inputs, stale legs, excessive tilt and e-stop lead to damping; outputs are clamped at
// the torque limits and are never NaN.  The telemetry is output only: nothing reads it back.  No allocation
// in step() after construction (the threaded RPC scheduler copies fixed-size requests, the gait included;
// the simulated-latency one solves in place).
#pragma once

#include <array>
#include <memory>

#include <Eigen/Dense>

#include "control/contact_stage.h"
#include "control/controller_config.h"
#include "control/gait_switch_policy.h"
#include "control/heuristic_adaptation.h"
#include "control/joint_commands.h"
#include "control/leg_references.h"
#include "control/plan_executor.h"
#include "control/rpc_scheduler.h"
#include "estimation/state_estimator.h"
#include "gait/gait_scheduler.h"
#include "legctl/leg_controller.h"
#include "model/robot_model.h"

namespace cheetah::control {

enum class Mode : int8_t { kPassive = 0, kStandUp = 1, kStand = 2, kLocomotion = 3, kDamping = 4 };
const char* mode_name(Mode m);

struct OperatorInput {
  Eigen::Vector2d v_des_B = Eigen::Vector2d::Zero();  // forward, left [m/s]
  double yaw_rate_des = 0.0;                          // [rad/s]
  double body_height = 0.0;                           // [m]; 0 = the robot's nominal
  const GaitDef* gait = nullptr;                      // a standard_gaits() entry; nullptr = trot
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

// What the controller did this tick; written by step(), read by nobody inside the controller.
struct ControllerTelemetry {
  Mode mode = Mode::kPassive;
  GaitId gait = GaitId::kStand;           // the gait in force (the recovery gait is a trot)
  bool fallback = false;                  // at least one stance leg ran on the heuristics this tick
  bool recovering = false;                // push-recovery stepping active
  bool tracking = false;                  // the plan-tracking feedback corrected the stance forces this tick
  Eigen::Vector2d v_cmd_B = Eigen::Vector2d::Zero();  // ramped command in force
  double yaw_rate_cmd = 0.0;
  std::array<LegTarget, 4> leg{};         // force / footstep chosen per leg
  std::array<bool, 4> scheduled_stance{};
  // Model-parameter adaptation (control/heuristic_adaptation.h): the values in force (the file's when a law
  // is off) and, per leg, a touchdown this tick with the footstep it was sent to.
  AdaptedValues adaptation;
  std::array<TouchdownTelemetry, 4> touchdown{};
  const rpc::RpcPlan* plan = nullptr;     // newest plan (may be nullptr)
  bool new_plan = false;                  // it arrived this tick
  uint64_t ticks = 0, fallback_ticks = 0, nonfinite_inputs = 0, stale_leg_events = 0;
  const char* message = "";               // last notable event (a static string)
};

class LocomotionController {
 public:
  // The model must outlive the controller.  The RPC's builder context is the scheduler's solver's.  Throws
  // std::invalid_argument for a model without four legs or without a scheduler, or for an adaptation law
  // (config.adaptation) whose heuristic is off in the solver's heuristics.
  LocomotionController(const RobotModel& model, const ControllerConfig& config, const rpc::RpcConfig& rpc_config,
                       std::unique_ptr<RpcScheduler> scheduler);
  ~LocomotionController();

  // One control tick.  Always writes a safe, finite command.  Returns false when the tick had to fall back
  // to damping because of bad input (message in telemetry().message).
  bool step(const SensorInput& in, const OperatorInput& cmd, JointCommands* out);

  const ControllerTelemetry& telemetry() const { return tel_; }
  const StateEstimate& estimate() const { return estimator_.estimate(); }
  const GaitScheduler& gait_scheduler() const { return gait_; }
  RpcScheduler& rpc() { return plan_.scheduler(); }
  const PlanExecutor& plan_executor() const { return plan_; }
  const ControllerConfig& config() const { return cfg_; }
  Mode mode() const { return mode_; }

 private:
  // A tick, in order.
  bool check_input(const SensorInput& in, JointCommands* out);
  bool legs_stale(const SensorInput& in);
  void estimate_state(const SensorInput& in, double dt);
  void update_mode(const SensorInput& in, const OperatorInput& cmd, bool stale);
  void ramp_command(const OperatorInput& cmd, double dt);
  void adapt_period();
  double step_scale() const;
  void balance(const SensorInput& in, const OperatorInput& cmd, double dt, JointCommands* out);
  void update_adaptation(const SensorInput& in);
  void finalize(const SensorInput& in, JointCommands* out);
  void publish_telemetry();

  void enter(Mode m, const SensorInput& in, const char* reason = nullptr);
  void passive(JointCommands* out) const;
  void damping(JointCommands* out) const;
  void stand_up(const SensorInput& in, JointCommands* out);
  const GaitDef* select_gait(const OperatorInput& cmd, const rpc::StateVec& x, double t);
  rpc::RpcCommand rpc_command(const StateEstimate& est, double dt);
  void update_position_hold(const StateEstimate& est, double dt, rpc::RpcCommand* rcmd);
  void drive_legs(const SensorInput& in, JointCommands* out);
  rpc::StateVec state_vector() const;
  // Leg i's foot as the NLP sees it: the contact point under the estimated foot sphere centre.
  Eigen::Vector3d contact_point_W(int i) const;

  const RobotModel& model_;
  ControllerConfig cfg_;
  PlanExecutor plan_;
  StateEstimator estimator_;
  GaitScheduler gait_;
  GaitSwitchPolicy switch_policy_;
  ContactStage contact_stage_;
  LegReferenceStage references_;
  LegController legs_;
  HeuristicAdaptation adaptation_;
  ControllerTelemetry tel_;

  // Controller state (the telemetry is a copy of parts of it).
  Mode mode_ = Mode::kPassive;
  const char* message_ = "";
  uint64_t ticks_ = 0, fallback_ticks_ = 0, nonfinite_inputs_ = 0, stale_leg_events_ = 0;
  double t_prev_ = -1.0, t_mode_ = 0.0;
  bool airborne_seen_ = false;  // stand-up: free fall seen (under 0.3 g for 20 ms): a landing ends it
  double low_g_since_ = -1.0;   // time the specific force went under 0.3 g (-1: it is not)
  bool estimator_started_ = false;
  std::array<double, 12> q_mode_start_{}, q_stand_{};
  std::array<double, 4> t_leg_valid_{};
  Eigen::Vector2d v_cmd_B_ = Eigen::Vector2d::Zero();  // the ramped command
  double yaw_rate_cmd_ = 0.0;
  bool hold_set_ = false;                          // p_hold_W_ is the anchor of the current rest command
  Eigen::Vector2d p_hold_W_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d hold_speed_W_ = Eigen::Vector2d::Zero();  // low-passed CoM velocity for the hold's gate
  double height_des_ = 0.0;
  const GaitDef* current_gait_ = nullptr;
  GaitDef gait_in_force_;  // current_gait_ at the scheduler's period (balance())
  std::array<double, 8> hips_xy_{};  // the hips' (x, y) in the body frame, for (2.27)
  const GaitDef* stand_gait_ = nullptr;
  const GaitDef* trot_gait_ = nullptr;
  // This tick's stage results.
  ContactDecision contacts_;
  PlanStageOutput plan_out_;
  std::array<Eigen::Vector3d, 4> p_contact_W_{};
  bool recovering_ = false, fallback_ = false;
};

}  // namespace cheetah::control
