// Locomotion heuristics of thesis Appendix C.  Each is a small pure function: the regularization reference
// and the initial guess of the RPC, and the fallback command when no synchronized solution is available
// (thesis 5.5).  No allocation; usable in the 1 kHz loop.  The functions are the forms only: which of them
// shape the references is HeuristicParams::enabled, applied by the problem builder (rpc/problem_builder.cpp).
//
// Footstep heuristics return a vector from the CoM to the foot, projected on the ground plane (P^T P zeroes
// the z component); the caller adds the CoM position and the ground height.
#pragma once

#include <Eigen/Dense>

#include "heuristics/heuristic_params.h"

namespace cheetah {

struct GaitDef;

namespace heuristics {

// R(Theta) for Theta = (roll, pitch, yaw), Z-Y-X convention: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_rpy(const Eigen::Vector3d& rpy);
// Rz(yaw).
Eigen::Matrix3d rotation_yaw(double yaw);
// P^T P v: the ground-plane projection (z set to zero).
inline Eigen::Vector3d ground_projection(const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x(), v.y(), 0.0); }

// ---- Table C.1: analytic heuristics ----
// Hip-centred stepping (4.20): H_r(Theta) = P^T P (R(Theta) r_hip), r_hip the hip in the body frame [m].
Eigen::Vector3d hip_centred_step(const Eigen::Vector3d& rpy, const Eigen::Vector3d& hip_B);
// Capture point: H_r = P^T P (gain * sqrt(p_z / |g|) (pdot - pdot_des)) [m].  p_z is the CoM height above
// the ground; negative heights are treated as zero.
Eigen::Vector3d capture_point_step(double p_z, double gravity, const Eigen::Vector3d& pdot_W,
                                   const Eigen::Vector3d& pdot_des_W, double gain = 1.0);
// Impulse scaling: vertical force of one stance foot, H_f = m g xi / sum_i s_i [N].  Zero when no foot is in
// stance (a flight phase).
Eigen::Vector3d impulse_scaling_force(double mass, double gravity, double xi, int num_stance);
// xi of a gait: the cycle time over the time during which at least one foot is in stance, so that the
// vertical impulse over a cycle equals m g T_P (trot 1, bound 1.25, pronk 1/0.3).  Exact (interval union).
// A static gait gives 1.
double gait_impulse_factor(const GaitDef& gait);
// Centripetal acceleration: the total force m (Thetadot x pdot) that turns the velocity with the body [N];
// split over the stance feet by the caller.
Eigen::Vector3d centripetal_force(double mass, const Eigen::Vector3d& thetadot, const Eigen::Vector3d& pdot_W);

// ---- Table C.2: extracted heuristics (parameters from config/heuristics/*.yaml) ----
// Translational stepping: a1 .* pdot_H + a0, projected on the ground [m].
Eigen::Vector3d translational_step(const HeuristicParams& p, const Eigen::Vector3d& pdot_H);
// In-place turning: turn_gain * yawdot * (z x P r_hip_B) + a0 [m] (heading frame).
Eigen::Vector3d in_place_turning_step(const HeuristicParams& p, double yawdot, const Eigen::Vector3d& hip_B);
// High-speed turning: a1 .* (pdot x Thetadot) + a0 with pdot x Thetadot ~ (pdot_y yawdot, -pdot_x yawdot, 0)
// (4.27) [m] (heading frame).
Eigen::Vector3d high_speed_turning_step(const HeuristicParams& p, const Eigen::Vector3d& pdot_H, double yawdot);
// Orientation compensation: (roll, pitch) = (a1[0] pdot_y + a0[0], a1[1] pdot_x + a0[1]) [rad].
Eigen::Vector2d orientation_compensation(const HeuristicParams& p, const Eigen::Vector3d& pdot_H);
// Periodic orientation: (roll, pitch) = b .* sin(c .* Phi + d) [rad].
Eigen::Vector2d periodic_orientation(const HeuristicParams& p, double phase);
// Height compensation: a2 v^2 + a1 v + a0 with v = pdot_x,H [m] (offset on the commanded height).
double height_compensation(const HeuristicParams& p, double pdot_x_H);

}  // namespace heuristics
}  // namespace cheetah
