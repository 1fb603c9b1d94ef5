// Leg control (thesis 2.20-2.24): swing legs track a Cartesian reference, stance legs produce a ground force;
// the result is a joint command per motor for the leg boards, which apply
//     tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff      (clamped to the actuator limit).
//
// Swing (body-frame reference p_ref, v_ref, a_ref):
//   tau_FF = J^T Lambda (a_ref - Jdot qd) + C qd + G                                      (2.20)
//   tau_FB = J^T [Kp (p_ref - p) + Kd (v_ref - v)]                                         (2.21)
//   tau    = tau_FF + tau_FB (+ the model's joint friction at qd_des, see friction_speed_rad_s)  (2.22)
//   Kp_jj = omega_swing^2 Lambda_jj(q),  Kd_jj = 2 zeta omega_swing Lambda_jj(q)           (2.23)
//   Lambda = (J M^-1 J^T)^-1 with its eigenvalues capped at lambda_max_kg (near a straight knee Lambda is
//   unbounded along the leg and the gains would be too), G and C qd from leg_dynamics.h.  The whole tau goes into tau_ff
//   (Cartesian feedback at the control rate); q_des / qd_des are the joint reference from inverse kinematics
//   and J^-1 v_ref, used with the optional joint gains kp_joint_swing / kd_joint_swing.
// Stance (ground reaction force f_grf on the robot, body frame):
//   tau = J^T f_foot with f_foot = -f_grf (2.24): the foot pushes on the ground with -f_grf so that the
//   ground pushes on the robot with +f_grf.  Optional joint damping kd_joint_stance towards qd_des = J^-1 v_ref.
// Passive: damping only (kp = 0, kd = kd_safe, tau_ff = 0).
//
// Safety: tau_ff is clamped to +-tau_max per joint, kp to [0, kp_max], kd to [0, kd_max], q_des to the joint
// limits [q_min, q_max], qd_des to +-qd_max.  A leg with any
// non-finite input gets the passive damping command (q_des = q when finite, else 0) and its status is an error;
// the output never contains NaN.  No allocation in update().
#pragma once

#include <array>

#include <Eigen/Dense>

#include "model/robot_model.h"

namespace cheetah {

enum class LegMode { kPassive = 0, kSwing = 1, kStance = 2 };

struct LegControllerParams {
  double omega_swing = 60.0;      // desired natural frequency of the swing foot [rad/s] (2.23)
  double zeta_swing = 0.8;        // damping ratio of the swing foot
  double kp_joint_swing = 0.0;    // joint gains sent to the board in swing [N m/rad], [N m s/rad]
  double kd_joint_swing = 0.0;
  double kd_joint_stance = 0.0;   // joint damping in stance [N m s/rad]
  double kd_safe = 1.0;           // damping of the passive / fault command [N m s/rad]
  double kp_max = 500.0;          // board ranges
  double kd_max = 5.0;
  double lambda_max_kg = 5.0;     // cap of the operational-space inertia eigenvalues [kg]
  bool feedforward = true;        // include tau_FF (2.20) in swing
  // Swing feed-forward also cancels the model's joint friction (viscous damping + Coulomb) at the reference
  // joint rate qd_des (not the measured one, which would be positive feedback); the smoothing speed of the
  // Coulomb term [rad/s].  0 disables.
  double friction_speed_rad_s = 0.1;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81);
};

struct LegReference {
  LegMode mode = LegMode::kPassive;
  Eigen::Vector3d p_ref_B = Eigen::Vector3d::Zero();   // swing: foot position in the body frame [m]
  Eigen::Vector3d v_ref_B = Eigen::Vector3d::Zero();   // foot velocity relative to the body [m/s]
  Eigen::Vector3d a_ref_B = Eigen::Vector3d::Zero();   // [m/s^2]
  Eigen::Vector3d f_grf_B = Eigen::Vector3d::Zero();   // stance: ground force on the robot, body frame [N]
};

struct JointCommand {
  double q_des = 0.0, qd_des = 0.0, kp = 0.0, kd = 0.0, tau_ff = 0.0;
};

struct LegCommand {
  std::array<JointCommand, 3> joint{};
  Eigen::Vector3d tau_unclamped = Eigen::Vector3d::Zero();  // the torque before clamping [N m]
  bool saturated = false;                                    // some tau_ff was clamped
  bool fault = false;                                        // non-finite input: passive command sent
};

class LegController {
 public:
  // The model must outlive the controller.
  LegController(const RobotModel& model, const LegControllerParams& params = {});

  // One leg.  q, qd: its joint state; R_WB: body orientation (for gravity).  Returns false on a fault (the
  // command is then the passive damping command, also for a leg index out of range); last_error() says why.
  bool update_leg(int leg, const LegReference& ref, const Eigen::Vector3d& q, const Eigen::Vector3d& qd,
                  const Eigen::Matrix3d& R_WB, LegCommand* out);
  const char* last_error() const { return error_; }
  const LegControllerParams& params() const { return params_; }
  void set_params(const LegControllerParams& p);

 private:
  void passive(int leg, const Eigen::Vector3d& q, LegCommand* out) const;
  const RobotModel& model_;
  LegControllerParams params_;
  char error_[128] = {0};  // fixed buffer: no allocation on the fault path
};

}  // namespace cheetah
