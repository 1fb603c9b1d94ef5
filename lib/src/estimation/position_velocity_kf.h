// Linear Kalman filter for body position/velocity and foot positions (thesis 2.14-2.19), at the control rate.
//
// State x = [p_W (3), v_W (3), p_foot_W,i (3 per leg)], 18 for the four legs.  The orientation comes from the
// orientation filter, so the model is linear:
//   p+ = p + dt v + dt^2/2 u,  v+ = v + dt u,  u = R_WB a_B + g_W        (2.14, 2.15: accelerometer as input)
//   p_foot,i+ = p_foot,i + w_p,i                                          (2.16: feet stay put, slip as noise)
// Measurements per leg, from the joint encoders through the forward kinematics:
//   p_foot,i - p    = R_WB p_foot,i^B(q_i)                       residual (2.17)
//   -v              = R_WB (omega_B x p_foot,i^B + J_i qd_i)     residual (2.18): a planted foot has zero velocity
//   p_foot,i^z      = h_i = ground_height + foot_radius          residual (2.19): the contact height of the foot
//                                                                 centre
// Swing-foot inflation: with trust_i in [0, 1] (the contact probability of leg i) the foot's process noise and
// the leg's three measurement noises are multiplied by 1 + (1 - trust_i) * swing_noise_scale, so swing legs
// stop informing the body state and their foot state follows the kinematics freely.
//
// The correction takes the scalar measurements one at a time (R is diagonal: the same update as the batch
// form with S = H P H^T + R, without forming or factorizing S), the four velocity readings of each axis as
// their inverse-variance-weighted mean; H is never formed, its rows being selections and differences of
// states.  Fixed-size matrices: no allocation in update().
#pragma once

#include <Eigen/Dense>

#include "model/robot_model.h"

namespace cheetah {

struct PositionVelocityKFParams {
  double accel_noise = 0.5;         // accelerometer input noise [m/s^2] (per sample, enters as dt * sigma)
  double position_process_noise = 1e-4;  // extra body position noise [m / sqrt(s)]
  double foot_process_noise = 2e-3;      // planted-foot slip [m / sqrt(s)]
  double foot_position_noise = 2e-3;     // kinematic relative foot position [m]
  double foot_velocity_noise = 0.05;     // kinematic relative foot velocity [m/s]
  double foot_height_noise = 5e-3;       // contact height [m]
  double swing_noise_scale = 1e6;        // inflation factor at trust 0
  double ground_height = 0.0;            // assumed ground height [m]
  double initial_position_sigma = 0.01;  // [m]
  double initial_velocity_sigma = 0.1;   // [m/s]
  double gravity = 9.81;                 // [m/s^2]
};

class PositionVelocityKF {
 public:
  static constexpr int kLegs = 4;
  static constexpr int kStates = 6 + 3 * kLegs;
  static constexpr int kMeas = 7 * kLegs;
  using StateVec = Eigen::Matrix<double, kStates, 1>;
  using StateMat = Eigen::Matrix<double, kStates, kStates>;

  // The model must have four legs (throws std::invalid_argument otherwise); it must outlive the filter.
  PositionVelocityKF(const RobotModel& model, const PositionVelocityKFParams& params = {});

  // Sets the body state; the feet are placed from the kinematics at the next update.
  void reset(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);

  // One predict + correct step.  R_WB and omega_B from the orientation filter, accel_B the accelerometer's
  // specific force [m/s^2], q / qd 12-arrays (3*leg + joint), trust per leg in [0, 1].
  // Returns false and leaves the state unchanged on a non-finite input or dt <= 0.
  bool update(double dt, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& omega_B,
              const Eigen::Vector3d& accel_B, const double* q, const double* qd, const double* trust);

  Eigen::Vector3d p_W() const { return x_.segment<3>(0); }
  Eigen::Vector3d v_W() const { return x_.segment<3>(3); }
  Eigen::Vector3d foot_W(int leg) const { return x_.segment<3>(6 + 3 * leg); }
  const StateVec& state() const { return x_; }
  const StateMat& covariance() const { return P_; }

 private:
  const RobotModel& model_;
  PositionVelocityKFParams params_;
  StateVec x_ = StateVec::Zero();
  StateMat P_ = StateMat::Identity();
  bool feet_initialized_ = false;
  StateVec Ph_, gain_;  // workspaces of correct()

  // x, P corrected by the scalar measurement z = x[plus] - x[minus] (+ noise of variance r; an index < 0
  // drops that term).  False (state partly corrected) when the innovation variance is not positive and finite.
  bool correct(int plus, int minus, double z, double r);
  // Puts back the state before the update; returns false.
  bool restore(const StateVec& x, const StateMat& P);
};

}  // namespace cheetah
