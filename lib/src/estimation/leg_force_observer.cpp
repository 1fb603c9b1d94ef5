#include "estimation/leg_force_observer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "legctl/leg_dynamics.h"

namespace cheetah {

LegForceObserver::LegForceObserver(const LegParams& leg, const LegForceObserverParams& params)
    : leg_(&leg), params_(params) {
  if (!(params.gain > 0.0) || !std::isfinite(params.gain))
    throw std::invalid_argument("LegForceObserverParams: gain must be finite and > 0");
  if (!(params.friction_speed_rad_s > 0.0) || !std::isfinite(params.friction_speed_rad_s))
    throw std::invalid_argument("LegForceObserverParams: friction_speed_rad_s must be finite and > 0");
}

bool LegForceObserver::update(double dt, const Eigen::Vector3d& q, const Eigen::Vector3d& qd,
                              const Eigen::Vector3d& tau, const Eigen::Vector3d& accel_B) {
  if (!leg_ || !(dt > 0.0) || !std::isfinite(dt) || !q.allFinite() || !qd.allFinite() || !tau.allFinite() ||
      !accel_B.allFinite())
    return false;
  const LegParams& leg = *leg_;
  const LegLinkFrames frames = leg_link_frames(leg, q);
  const Eigen::Vector3d G = leg_gravity_torque(leg, frames, -accel_B);
  const Eigen::Vector3d p = leg_mass_matrix(leg, frames) * qd;
  const double K = params_.gain;
  if (!started_) {
    r_ = G - tau;  // static balance
    integral_ = p - r_ / K;
    started_ = true;
    return true;
  }
  const Eigen::Vector3d drive = tau - G - leg_joint_friction(leg, qd, params_.friction_speed_rad_s) +
                                leg_kinetic_energy_gradient(leg, frames, qd);
  integral_ += (drive + r_) * dt;
  r_ = K * (p - integral_);
  return true;
}

}  // namespace cheetah
