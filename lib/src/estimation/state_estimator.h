// The estimation pipeline of one control tick, in the order the controller needs it:
//   1. orientation filter (2.11-2.13)                                       -> R_WB, omega_B
//   2. foot force from joint torques through the leg dynamics (momentum observer, leg_force_observer.h;
//      J^T f = tau_ext) and foot height from the kinematics and the last body position estimate
//   3. probabilistic contact fusion (2.28-2.38) with the schedule's phase prior
//   4. event-based gait FSM (Fig. 2-9): normal / early contact / late contact
//   5. linear Kalman filter (2.14-2.19) with the foot trust ramped from the fused contact probability
// Holds all workspaces; no allocation in update().
#pragma once

#include <array>

#include <Eigen/Dense>

#include "estimation/contact_estimator.h"
#include "estimation/gait_event_fsm.h"
#include "estimation/leg_force_observer.h"
#include "estimation/orientation_filter.h"
#include "estimation/position_velocity_kf.h"
#include "model/robot_model.h"

namespace cheetah {

struct StateEstimatorParams {
  OrientationFilterParams orientation;
  PositionVelocityKFParams kf;
  ContactEstimatorParams contact;
  GaitEventParams events;
  LegForceObserverParams force_observer;
  // false: the static estimate f_grf = -(J^T)^-1 tau (reads back the commanded force of a leg in the air).
  bool use_force_observer = true;
  // Foot trust for the Kalman filter from the fused contact probability P: 0 below trust_zero_probability,
  // 1 above trust_full_probability, linear between.  (A planted foot at exactly its contact height scores
  // P(c | p_z) = 1/2 in (2.33), so P itself is too soft a weight for the swing inflation.)
  double trust_zero_probability = 0.5;
  double trust_full_probability = 0.8;
  // Linear-acceleration compensation of the tilt correction: the body acceleration, taken as the low-passed
  // derivative of the Kalman velocity (time constant below), is removed from the accelerometer before (2.12).
  // 0 disables (the thesis' filter).
  double accel_compensation_tau_s = 0.01;
};

struct StateEstimatorInput {
  double dt = 0.001;                                       // [s]
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();       // gyro [rad/s]
  Eigen::Vector3d accel_B = Eigen::Vector3d(0, 0, 9.81);   // accelerometer specific force [m/s^2]
  Eigen::Quaterniond quat_WB_imu = Eigen::Quaterniond::Identity();  // used with use_imu_quaternion
  std::array<double, 12> q{}, qd{}, tau{};                 // joints, 3*leg + joint [rad, rad/s, N m];
                                                           // tau: the torque the motors apply
  std::array<bool, 4> scheduled_stance{{true, true, true, true}};
  std::array<double, 4> subphase{{0.5, 0.5, 0.5, 0.5}};    // of the scheduled stance / swing, [0, 1]
};

struct StateEstimate {
  Eigen::Quaterniond quat_WB = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> foot_W{}, f_grf_W{};
  std::array<ContactEstimate, 4> contact{};
  std::array<GaitEventState, 4> events{};
  std::array<double, 4> foot_height{};   // foot centre above its contact height [m]
};

class StateEstimator {
 public:
  // The model (four legs) must outlive the estimator.
  StateEstimator(const RobotModel& model, const StateEstimatorParams& params = {});
  // Sets the body pose and velocity (orientation bias and FSMs reset).
  void reset(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W, const Eigen::Quaterniond& quat_WB);
  // One tick.  Returns false on a non-finite input or dt <= 0; the estimate is then unchanged.
  bool update(const StateEstimatorInput& in);
  const StateEstimate& estimate() const { return est_; }
  // Gyro bias estimate of the orientation filter [rad/s].
  const Eigen::Vector3d& gyro_bias() const { return orientation_.gyro_bias(); }
  const StateEstimatorParams& params() const { return params_; }

 private:
  const RobotModel& model_;
  StateEstimatorParams params_;
  OrientationFilter orientation_;
  PositionVelocityKF kf_;
  ContactEstimator contact_;
  std::array<GaitEventFsm, 4> fsm_;
  std::array<LegForceObserver, 4> force_observer_;
  StateEstimate est_;
  Eigen::Vector3d a_lin_W_ = Eigen::Vector3d::Zero();
};

}  // namespace cheetah
