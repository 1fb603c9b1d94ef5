// Contact force of one leg from its joint torques through the leg dynamics: a generalized-momentum
// disturbance observer (the force estimate the thesis' contact fusion takes from its reference [7]).
//
// Leg on the trunk, trunk treated as non-rotating with the accelerometer's specific force a_B (so the links
// feel the effective gravity g_eff_B = -a_B):
//   M(q) qdd + C(q, qd) qd + G(q) + D(qd) = tau + tau_ext,     tau_ext = J^T f_grf_B
// With the momentum p = M qd, p_dot = tau + tau_ext - G - D + 1/2 d/dq (qd^T M qd), no joint acceleration is
// needed.  The observer
//   r = K (p - integral(tau - G - D + 1/2 d/dq (qd^T M qd) + r) dt)
// gives r_dot = K (tau_ext - r): the external torque low-passed at K [1/s].  Then f_grf_B solves J^T f = r.
// Where the static estimate -(J^T)^-1 tau reads back whatever force the controller commands (a leg pushing
// 40 N into the air "measures" 40 N), this one sees only what the ground returns.
// M, G from leg_dynamics.h / the model (links and reflected rotor inertia), D the model's joint damping and
// Coulomb friction.  No allocation.
#pragma once

#include <Eigen/Dense>

#include "model/robot_model.h"

namespace cheetah {

struct LegForceObserverParams {
  double gain = 150.0;                // K [1/s] (discrete update stable for K dt < 2: any dt below 13 ms)
  double friction_speed_rad_s = 0.1;  // smoothing speed of the Coulomb friction model
};

class LegForceObserver {
 public:
  LegForceObserver() = default;
  // The leg must outlive the observer.
  LegForceObserver(const LegParams& leg, const LegForceObserverParams& params);
  // The next update starts from the static estimate tau_ext = G - tau.
  void reset() { started_ = false; }
  // One step; accel_B is the accelerometer's specific force (body frame).  Returns false (state kept) on a
  // non-finite input, dt <= 0 or an observer built without a leg.
  bool update(double dt, const Eigen::Vector3d& q, const Eigen::Vector3d& qd, const Eigen::Vector3d& tau,
              const Eigen::Vector3d& accel_B);
  // Estimated external joint torque tau_ext = J^T f_grf_B [N m].
  const Eigen::Vector3d& tau_ext() const { return r_; }

 private:
  const LegParams* leg_ = nullptr;
  LegForceObserverParams params_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // p(0) - r(0)/K + integral(...)
  Eigen::Vector3d r_ = Eigen::Vector3d::Zero();
  bool started_ = false;
};

}  // namespace cheetah
