// Robot parameters (immutable after load) and the per-leg kinematics of an abad-hip-knee leg.
//
// Conventions (used across the library):
//  - body frame B: x forward, y left, z up; world frame W: z up.
//  - legs in file order; for quadrupeds FR, FL, BR, BL (thesis order); joints abad (about x), hip (about y),
//    knee (about y); joint vector q = (abad, hip, knee).
//  - the "hip frame" of a leg is body-aligned with its origin at the abad joint (LegParams::hip_B).
//  - side = -1 for right legs, +1 for left legs; it mirrors every y offset.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

namespace cheetah {

// A load error names the file, the key and what was expected.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LinkInertia {
  double mass = 0.0;                                   // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       // in the link frame (at its joint) [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   // about the com, link frame [kg m^2]
};

struct LegParams {
  std::string name;
  Eigen::Vector3d hip_B = Eigen::Vector3d::Zero();  // abad joint location in the body frame [m]
  double side = 1.0;                                 // +1 left, -1 right
  double l_abad = 0.0;        // y offset abad axis -> hip joint (times side) [m]
  double l_hip = 0.0;         // thigh length [m]
  double l_knee = 0.0;        // shank length to foot centre [m]
  double knee_y_offset = 0.0; // shank y offset (times side) [m]
  double foot_radius = 0.0;   // [m]
  double thigh_radius = 0.0;  // the thigh's collision capsule (hip to knee) [m]
  double shank_radius = 0.0;  // the shank's collision capsule (knee to foot centre) [m]
  LinkInertia abad, thigh, shank;     // already mirrored for this leg's side
  Eigen::Vector3d q_min, q_max;       // joint limits for this leg [rad]
  Eigen::Vector3d tau_max;            // joint-side torque limit [N m]
  Eigen::Vector3d qd_max;             // joint speed limit [rad/s]
  Eigen::Vector3d gear_ratio;
  Eigen::Vector3d rotor_inertia;      // motor-side rotor inertia [kg m^2]
  Eigen::Vector3d damping;            // [N m s/rad]
  Eigen::Vector3d dry_friction;       // [N m]
  Eigen::Vector3d q_stand;            // nominal standing angles for this leg [rad]
};

struct RobotModel {
  std::string name;
  std::string source_file;
  // Lumped single-rigid-body model used by the controller (thesis Tables 2.1 / 2.2).
  double mass = 0.0;                                    // [kg]
  Eigen::Matrix3d inertia_B = Eigen::Matrix3d::Zero();  // [kg m^2]
  double body_length = 0.0, body_width = 0.0, body_height = 0.0;  // [m]
  // Multibody description used by the simulator.
  LinkInertia trunk;
  Eigen::Vector3d trunk_size = Eigen::Vector3d::Zero();  // collision box [m]
  std::vector<LegParams> legs;
  double nominal_body_height = 0.0;                       // [m]
  // The actuator file (motor-controller settings, mounting; read by the CAN host side and the leg boards,
  // apps/hw_bridge/actuator_config.h), resolved against the robot file's folder; "" when the file names none.
  std::string actuator_file;

  int num_legs() const { return static_cast<int>(legs.size()); }
  // Sum of trunk and link masses of the multibody description [kg].
  double multibody_mass() const;
};

// Loads a robot parameter file (config/robots/*.yaml).  Throws ModelError naming file and key.
RobotModel load_robot_model(const std::string& path);
// Same, from YAML text; `origin` names the source in error messages.
RobotModel parse_robot_model(const std::string& yaml_text, const std::string& origin);
// A copy with every length scaled by k and masses by k^3, inertias by k^5 (model-inaccuracy experiments):
// lumped and link masses, inertias, centres of mass, hip locations, link lengths, body and trunk sizes, nominal
// height.  Actuator figures (joint and torque limits, gear ratios, rotor inertia, damping, friction) and the
// joint angles (q_stand) are unchanged.  Throws ModelError unless k is a positive finite number.
RobotModel scaled_robot_model(const RobotModel& model, double k);

// ---- per-leg kinematics (kinematics.cpp) ----
// Foot centre relative to the abad joint, body-aligned ("hip frame") [m].
Eigen::Vector3d foot_position_hip(const LegParams& leg, const Eigen::Vector3d& q);
// Foot centre in the body frame [m].
Eigen::Vector3d foot_position_body(const LegParams& leg, const Eigen::Vector3d& q);
// d(foot position)/dq (3x3), same for the hip and body frames.
Eigen::Matrix3d foot_jacobian(const LegParams& leg, const Eigen::Vector3d& q);
// Jdot * qdot, the velocity-product term of the foot acceleration [m/s^2].
Eigen::Vector3d foot_jdot_qdot(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd);
// The three links of a leg at q in the hip frame: link i (abad, thigh, shank) has the orientation R[i], turns
// about joint i's axis axis[i] through origin[i], has its centre of mass at com[i] [m] and the inertia I[i]
// about it (R_i I_i R_i^T); Jv[i], Jw[i] map qd to the velocity of that centre and the link's angular
// velocity (joint j moves a point p at axis_j x (p - origin_j); columns j > i are zero).
struct LegLinkFrames {
  Eigen::Matrix3d R[3], I[3], Jv[3], Jw[3];
  Eigen::Vector3d axis[3], origin[3], com[3];
};
LegLinkFrames leg_link_frames(const LegParams& leg, const Eigen::Vector3d& q);
// Joint-space inertia of the leg alone (links plus reflected rotor inertia N^2 I_rotor), fixed trunk; the second
// form from the link frames at q.
Eigen::Matrix3d leg_mass_matrix(const LegParams& leg, const Eigen::Vector3d& q);
Eigen::Matrix3d leg_mass_matrix(const LegParams& leg, const LegLinkFrames& frames);
// Operational-space inertia at the foot, Lambda = (J M^-1 J^T)^-1 [kg].  Where J M^-1 J^T has an eigenvalue
// below kOpSpaceRankTolerance times its largest (straight knee: Lambda unbounded) *singular is set (when not
// NULL) and that eigenvalue is floored there, so the result stays finite but large.
constexpr double kOpSpaceRankTolerance = 1e-9;
Eigen::Matrix3d foot_op_space_inertia(const LegParams& leg, const Eigen::Vector3d& q, bool* singular = nullptr);
// Inverse kinematics for a foot position in the hip frame, analytic; knee-backward branch (knee >= 0 as in
// q_stand) with the foot below the hip axis in the abad-rotated frame; angles wrapped to (-pi, pi].
// Returns false when the target is out of reach (too far, too close, or inside the lateral offset around the
// abad axis) and then writes the solution of the clamped problem: the leg stretched or folded towards the
// target.  A non-finite target gives false and q_stand.  Joint limits are not applied (compare with
// q_min / q_max).
bool inverse_kinematics(const LegParams& leg, const Eigen::Vector3d& p_hip, Eigen::Vector3d* q_out);

}  // namespace cheetah
