// Fixed-trunk dynamics of one leg, for the swing feed-forward (2.20): M(q) qdd + C(q, qd) qd + G(q) = tau.
// M is the model's leg_mass_matrix (links + reflected rotor inertia); G and C qd are derived from the same link
// description, so the three are consistent (the leg's energy is conserved with tau = 0).
#pragma once

#include <Eigen/Dense>

#include "model/robot_model.h"

namespace cheetah {

// Centres of mass of the abad, thigh and shank links relative to the abad joint, body-aligned [m]
// (the link frames of leg_mass_matrix, model/robot_model.h).
void leg_link_coms_hip(const LegParams& leg, const Eigen::Vector3d& q, Eigen::Vector3d com_hip[3]);
// Potential energy of the leg links in a gravity field gravity_B (body frame, e.g. R_WB^T (0, 0, -9.81)) [J].
double leg_potential_energy(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& gravity_B);
// The terms below are exact derivatives of the link description (the link Jacobians), not finite
// differences; each has a form that takes the link frames at q (leg_link_frames) for callers that need more
// than one term at the same q.
// Gravity torque G = dU/dq: the joint torque that holds the leg still [N m].
Eigen::Vector3d leg_gravity_torque(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& gravity_B);
Eigen::Vector3d leg_gravity_torque(const LegParams& leg, const LegLinkFrames& frames, const Eigen::Vector3d& gravity_B);
// Velocity-product torque C(q, qd) qd = Mdot qd - 1/2 d/dq (qd^T M qd) [N m].
Eigen::Vector3d leg_coriolis_torque(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd);
Eigen::Vector3d leg_coriolis_torque(const LegParams& leg, const LegLinkFrames& frames, const Eigen::Vector3d& qd);
// Gradient of the kinetic energy in q, 1/2 d/dq (qd^T M qd) = Mdot qd - C qd [N m]: the term that, with G,
// drives the generalized momentum p = M qd (p_dot = tau + tau_ext - G + this).
Eigen::Vector3d leg_kinetic_energy_gradient(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd);
Eigen::Vector3d leg_kinetic_energy_gradient(const LegParams& leg, const LegLinkFrames& frames,
                                            const Eigen::Vector3d& qd);
// Joint friction of the model: viscous damping qd plus Coulomb friction F tanh(qd / speed) [N m], the torque
// the joints take away from the motors.
Eigen::Vector3d leg_joint_friction(const LegParams& leg, const Eigen::Vector3d& qd, double friction_speed_rad_s);

}  // namespace cheetah
