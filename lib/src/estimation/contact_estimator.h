// Probabilistic contact estimation (thesis 2.28-2.38).
//
// Per leg, three probabilities of contact are fused with a Kalman filter whose state is the contact
// probability vector:
//   prior   u_i   = P(c | s_Phi, Phi)   the phase model (erf form below), variance sigma_phase^2      (2.30, 2.31)
//   meas. 1 z1_i  = P(c | p_z)    = 1/2 [1 + erf((mu_zg - p_z) / (sigma_zg sqrt 2))], var sigma_pz^2  (2.33, 2.34)
//   meas. 2 z2_i  = P(c | f_z)    = 1/2 [1 + erf((f_z - mu_fc) / (sigma_fc sqrt 2))], var sigma_fz^2  (2.35, 2.36)
// with A = 0, B = I (2.32), H = [I; I] (2.38) and block-diagonal covariances (2.37).  Since every matrix is
// diagonal, the Kalman update decouples per leg into
//   P(c)_i = (u/s_phi^2 + z1/s_pz^2 + z2/s_fz^2) / (1/s_phi^2 + 1/s_pz^2 + 1/s_fz^2)
// which is what update() computes (the same numbers as the stacked matrix form).
//
// Phase model: with s = s_Phi (1 stance, 0 swing) and Phi the subphase of the current stance or swing,
//   P(c | s, Phi) = 1/2 ( s [erf((Phi - mu_c0)/(sigma_c0 sqrt2)) + erf((mu_c1 - Phi)/(sigma_c1 sqrt2))]
//                 + (1 - s) [2 + erf((mu_cb0 - Phi)/(sigma_cb0 sqrt2)) + erf((Phi - mu_cb1)/(sigma_cb1 sqrt2))] )
//
// Foot force from joint torques: the leg's static balance tau = J^T f_foot, where f_foot = -f_grf is the force
// the foot exerts on the ground, gives the ground reaction force on the robot
//   f_grf_B = -(J^T)^-1 tau      (damped near singular J),   f_z = (R_WB f_grf_B)_z.
// Pass tau with the leg's own dynamics removed when they matter (e.g. the swing feed-forward).
#pragma once

#include <Eigen/Dense>

#include "model/robot_model.h"

namespace cheetah {

struct PhaseContactModel {
  double mu_c0 = 0.0, sigma_c0 = 0.05;   // stance start: contact becomes likely after mu_c0
  double mu_c1 = 1.0, sigma_c1 = 0.05;   // stance end
  double mu_cb0 = 0.0, sigma_cb0 = 0.05; // swing start: contact still likely before mu_cb0
  double mu_cb1 = 1.0, sigma_cb1 = 0.05; // swing end: contact likely again after mu_cb1
};

struct ContactEstimatorParams {
  PhaseContactModel phase;
  double sigma_phase = 0.3;    // trust in the schedule (2.31)
  double mu_zg = 0.0;          // expected ground height of the foot centre, relative to the ground estimate [m]
  double sigma_zg = 0.02;      // terrain roughness [m]
  double sigma_pz = 0.3;       // trust in the height model (2.34)
  double mu_fc = 10.0;         // force at contact onset [N]
  double sigma_fc = 4.0;       // force estimate noise [N]
  double sigma_fz = 0.15;      // trust in the force model (2.36)
  double threshold = 0.5;      // contact declared when the fused probability exceeds this
};

// The phase prior P(c | s_Phi, Phi).
double phase_contact_probability(const PhaseContactModel& m, bool scheduled_stance, double subphase);
// P(c | p_z), P(c | f_z).
double height_contact_probability(const ContactEstimatorParams& p, double foot_height_m);
double force_contact_probability(const ContactEstimatorParams& p, double f_z_N);

// Ground reaction force on the robot at the foot, in the world frame, from the joint torques of one leg.
Eigen::Vector3d estimate_foot_force_W(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& tau,
                                      const Eigen::Matrix3d& R_WB);

struct ContactEstimate {
  double probability = 0.0;        // fused P(c)
  double prior = 0.0, p_height = 0.0, p_force = 0.0;
  bool contact = false;            // probability > threshold
};

class ContactEstimator {
 public:
  explicit ContactEstimator(const ContactEstimatorParams& params = {});
  // One leg: scheduled state and subphase, foot centre height above the assumed ground [m], vertical ground
  // reaction force [N].  Non-finite height or force measurements are left out of the fusion (the prior alone
  // remains); returns false when one was left out.
  bool update_leg(bool scheduled_stance, double subphase, double foot_height_m, double f_z_N,
                  ContactEstimate* out) const;
  const ContactEstimatorParams& params() const { return params_; }

 private:
  ContactEstimatorParams params_;
};

}  // namespace cheetah
