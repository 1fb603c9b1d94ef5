#include "rpc/delay_compensation.h"

#include <cmath>

namespace cheetah::rpc {

SolveTimeFilter::SolveTimeFilter(double alpha, double initial_s) : alpha_(alpha), value_(initial_s) {}

void SolveTimeFilter::update(double measured_s) {
  if (!std::isfinite(measured_s) || measured_s < 0.0) return;
  value_ += alpha_ * (measured_s - value_);
  ++count_;
}

StateVec predict_state(const StateVec& x, const AppliedInputs& u, const RpcPhysics& physics, double dt) {
  if (!(dt > 0.0)) return x;
  const Eigen::Vector3d p = x.segment<3>(0);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < u.num_legs; ++i) {
    if (!u.stance || !u.stance[i]) continue;
    force += u.f_W[i];
    torque += (u.p_foot_W[i] - p).cross(u.f_W[i]);
  }
  const Eigen::Vector3d a = force / physics.mass - Eigen::Vector3d(0.0, 0.0, physics.gravity);
  const double c = std::cos(x[5]), s = std::sin(x[5]);
  Eigen::Matrix3d Rz;
  Rz << c, -s, 0, s, c, 0, 0, 0, 1;
  const Eigen::Vector3d alpha = physics.inertia_B.inverse() * (Rz.transpose() * torque);
  StateVec out = x;
  out.segment<3>(0) += x.segment<3>(6) * dt + 0.5 * a * dt * dt;
  out.segment<3>(3) += x.segment<3>(9) * dt + 0.5 * alpha * dt * dt;
  out.segment<3>(6) += a * dt;
  out.segment<3>(9) += alpha * dt;
  return out;
}

void predict_phases(const GaitDef& gait, double dt, double* leg_phase, int num_legs) {
  if (gait.is_static() || !(dt > 0.0)) return;
  const double dphi = dt / gait.period_s;
  for (int i = 0; i < num_legs; ++i) {
    const double v = leg_phase[i] + dphi;
    leg_phase[i] = v - std::floor(v);
  }
}

}  // namespace cheetah::rpc
