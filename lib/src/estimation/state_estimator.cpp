#include "estimation/state_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cheetah {

StateEstimator::StateEstimator(const RobotModel& model, const StateEstimatorParams& params)
    : model_(model),
      params_(params),
      orientation_(params.orientation),
      kf_(model, params.kf),
      contact_(params.contact) {
  if (model.num_legs() != 4) throw std::invalid_argument("StateEstimator: needs a four-legged model");
  for (auto& f : fsm_) f = GaitEventFsm(params.events);
  for (int i = 0; i < 4; ++i) force_observer_[i] = LegForceObserver(model.legs[i], params.force_observer);
  reset(Eigen::Vector3d(0.0, 0.0, model.nominal_body_height), Eigen::Vector3d::Zero(),
        Eigen::Quaterniond::Identity());
}

void StateEstimator::reset(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                           const Eigen::Quaterniond& quat_WB) {
  orientation_.reset(quat_WB);
  kf_.reset(p_W, v_W);
  for (auto& f : fsm_) f.reset();
  for (auto& o : force_observer_) o.reset();
  est_ = StateEstimate{};
  a_lin_W_.setZero();
  est_.quat_WB = quat_WB.normalized();
  est_.R_WB = est_.quat_WB.toRotationMatrix();
  est_.rpy = rpy_from_quat(est_.quat_WB);
  est_.p_W = p_W;
  est_.v_W = v_W;
}

bool StateEstimator::update(const StateEstimatorInput& in) {
  if (!(in.dt > 0.0) || !std::isfinite(in.dt)) return false;
  for (int k = 0; k < 12; ++k)
    if (!std::isfinite(in.q[k]) || !std::isfinite(in.qd[k]) || !std::isfinite(in.tau[k])) return false;
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(in.subphase[i])) return false;
  // 1. Orientation (keeps its state on bad input).
  const OrientationFilter orientation_before = orientation_;
  const std::array<LegForceObserver, 4> observers_before = force_observer_;
  const std::array<GaitEventFsm, 4> fsm_before = fsm_;
  const bool compensate = params_.accel_compensation_tau_s > 0.0;
  if (!orientation_.update(in.dt, in.omega_B, in.accel_B, &in.quat_WB_imu, compensate ? &a_lin_W_ : nullptr))
    return false;
  const Eigen::Matrix3d R = orientation_.R_WB();

  // 2-4. Contact.
  StateEstimate next = est_;
  std::array<double, 4> trust{};
  for (int i = 0; i < 4; ++i) {
    const LegParams& leg = model_.legs[i];
    const Eigen::Vector3d q(in.q[3 * i], in.q[3 * i + 1], in.q[3 * i + 2]);
    const Eigen::Vector3d qd(in.qd[3 * i], in.qd[3 * i + 1], in.qd[3 * i + 2]);
    const Eigen::Vector3d tau(in.tau[3 * i], in.tau[3 * i + 1], in.tau[3 * i + 2]);
    if (params_.use_force_observer) {
      force_observer_[i].update(in.dt, q, qd, tau, in.accel_B);  // inputs checked above
      next.f_grf_W[i] = estimate_foot_force_W(leg, q, -force_observer_[i].tau_ext(), R);
    } else {
      next.f_grf_W[i] = estimate_foot_force_W(leg, q, tau, R);
    }
    const double foot_z = est_.p_W.z() + (R * foot_position_body(leg, q)).z();
    next.foot_height[i] = foot_z - (params_.kf.ground_height + leg.foot_radius);
    contact_.update_leg(in.scheduled_stance[i], in.subphase[i], next.foot_height[i], next.f_grf_W[i].z(),
                        &next.contact[i]);
    fsm_[i].update(in.dt, in.scheduled_stance[i], in.subphase[i], next.contact[i].contact);
    next.events[i] = fsm_[i].state();
    const double span = params_.trust_full_probability - params_.trust_zero_probability;
    trust[i] = span > 0.0
                   ? std::clamp((next.contact[i].probability - params_.trust_zero_probability) / span, 0.0, 1.0)
                   : (next.contact[i].probability >= params_.trust_full_probability ? 1.0 : 0.0);
  }

  // 5. Position / velocity.
  if (!kf_.update(in.dt, R, orientation_.omega_B(), in.accel_B, in.q.data(), in.qd.data(), trust.data())) {
    orientation_ = orientation_before;
    force_observer_ = observers_before;
    fsm_ = fsm_before;
    return false;
  }
  next.quat_WB = orientation_.quat_WB();
  next.R_WB = R;
  next.rpy = orientation_.rpy();
  next.omega_B = orientation_.omega_B();
  next.p_W = kf_.p_W();
  next.v_W = kf_.v_W();
  if (compensate) {
    const double alpha = in.dt / (params_.accel_compensation_tau_s + in.dt);
    a_lin_W_ += alpha * ((next.v_W - est_.v_W) / in.dt - a_lin_W_);
  }
  for (int i = 0; i < 4; ++i) next.foot_W[i] = kf_.foot_W(i);
  est_ = next;
  return true;
}

}  // namespace cheetah
