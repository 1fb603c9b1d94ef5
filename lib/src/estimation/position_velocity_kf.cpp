#include "estimation/position_velocity_kf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cheetah {

PositionVelocityKF::PositionVelocityKF(const RobotModel& model, const PositionVelocityKFParams& params)
    : model_(model), params_(params) {
  if (model.num_legs() != kLegs)
    throw std::invalid_argument("PositionVelocityKF: needs a four-legged model, '" + model.name + "' has " +
                                std::to_string(model.num_legs()));
  reset(Eigen::Vector3d(0.0, 0.0, model.nominal_body_height), Eigen::Vector3d::Zero());
}

void PositionVelocityKF::reset(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  x_.setZero();
  x_.segment<3>(0) = p_W;
  x_.segment<3>(3) = v_W;
  P_.setZero();
  const double sp = params_.initial_position_sigma, sv = params_.initial_velocity_sigma;
  P_.diagonal().segment<3>(0).setConstant(sp * sp);
  P_.diagonal().segment<3>(3).setConstant(sv * sv);
  P_.diagonal().segment<3 * kLegs>(6).setConstant(sp * sp);
  feet_initialized_ = false;
}

// One scalar measurement z = x[plus] - x[minus] + noise of variance r (an index < 0: that term is absent).
bool PositionVelocityKF::correct(int plus, int minus, double z, double r) {
  StateVec& a = Ph_;  // P h
  double hx, s;
  if (plus >= 0 && minus >= 0) {
    a = P_.col(plus) - P_.col(minus);
    hx = x_[plus] - x_[minus];
    s = a[plus] - a[minus] + r;
  } else if (plus >= 0) {
    a = P_.col(plus);
    hx = x_[plus];
    s = a[plus] + r;
  } else {
    a = -P_.col(minus);
    hx = -x_[minus];
    s = -a[minus] + r;
  }
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  gain_ = a / s;
  x_ += gain_ * (z - hx);
  P_.noalias() -= gain_ * a.transpose();
  return true;
}

bool PositionVelocityKF::restore(const StateVec& x, const StateMat& P) {
  x_ = x;
  P_ = P;
  return false;
}

bool PositionVelocityKF::update(double dt, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& omega_B,
                                const Eigen::Vector3d& accel_B, const double* q, const double* qd,
                                const double* trust) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !R_WB.allFinite() || !omega_B.allFinite() || !accel_B.allFinite())
    return false;
  for (int k = 0; k < 3 * kLegs; ++k)
    if (!std::isfinite(q[k]) || !std::isfinite(qd[k])) return false;
  for (int i = 0; i < kLegs; ++i)
    if (!std::isfinite(trust[i])) return false;

  // Kinematic measurements.
  Eigen::Matrix<double, kMeas, 1> z;
  Eigen::Matrix<double, kMeas, 1> r_diag;
  double inflate[kLegs];
  for (int i = 0; i < kLegs; ++i) {
    const LegParams& leg = model_.legs[i];
    const Eigen::Vector3d qi(q[3 * i], q[3 * i + 1], q[3 * i + 2]);
    const Eigen::Vector3d qdi(qd[3 * i], qd[3 * i + 1], qd[3 * i + 2]);
    const Eigen::Vector3d p_B = foot_position_body(leg, qi);
    const Eigen::Vector3d v_rel_B = omega_B.cross(p_B) + foot_jacobian(leg, qi) * qdi;
    z.segment<3>(3 * i) = R_WB * p_B;
    // A foot sphere rolling without slip: its centre (the tracked foot point) moves at w_shank x (r z_W) while
    // the contact point stays put, so the planted centre is not at rest.  Without this the body velocity
    // reads low by about w_shank r (7 % at 1 m/s on the Mini Cheetah).  Hip and knee turn about the
    // abad-rotated y axis.
    const Eigen::Vector3d y_abad(0.0, std::cos(qi[0]), std::sin(qi[0]));
    const Eigen::Vector3d w_shank_W =
        R_WB * (omega_B + qdi[0] * Eigen::Vector3d::UnitX() + (qdi[1] + qdi[2]) * y_abad);
    const Eigen::Vector3d v_roll_W = w_shank_W.cross(Eigen::Vector3d(0.0, 0.0, leg.foot_radius));
    z.segment<3>(12 + 3 * i) = R_WB * v_rel_B - v_roll_W;
    z(24 + i) = params_.ground_height + leg.foot_radius;
    inflate[i] = 1.0 + (1.0 - std::clamp(trust[i], 0.0, 1.0)) * params_.swing_noise_scale;
    r_diag.segment<3>(3 * i).setConstant(params_.foot_position_noise * params_.foot_position_noise * inflate[i]);
    r_diag.segment<3>(12 + 3 * i)
        .setConstant(params_.foot_velocity_noise * params_.foot_velocity_noise * inflate[i]);
    r_diag(24 + i) = params_.foot_height_noise * params_.foot_height_noise * inflate[i];
  }
  if (!feet_initialized_) {
    for (int i = 0; i < kLegs; ++i) x_.segment<3>(6 + 3 * i) = x_.segment<3>(0) + z.segment<3>(3 * i);
    feet_initialized_ = true;
  }

  const StateVec x_before = x_;
  const StateMat P_before = P_;
  // Predict (2.14-2.16).
  const Eigen::Vector3d u = R_WB * accel_B + Eigen::Vector3d(0.0, 0.0, -params_.gravity);
  x_.segment<3>(0) += dt * x_.segment<3>(3) + 0.5 * dt * dt * u;
  x_.segment<3>(3) += dt * u;
  // P = A P A^T with A = [I dt I 0; 0 I 0; 0 0 I], done blockwise.
  P_.block<3, kStates>(0, 0) += dt * P_.block<3, kStates>(3, 0);
  P_.block<kStates, 3>(0, 0) += dt * P_.block<kStates, 3>(0, 3);
  const double qa = params_.accel_noise * dt;
  P_.diagonal().segment<3>(0).array() +=
      params_.position_process_noise * params_.position_process_noise * dt + 0.25 * qa * qa * dt * dt;
  P_.diagonal().segment<3>(3).array() += qa * qa;
  for (int i = 0; i < kLegs; ++i)
    P_.diagonal().segment<3>(6 + 3 * i).array() +=
        params_.foot_process_noise * params_.foot_process_noise * dt * inflate[i];

  // Correct (2.17-2.19).  R is diagonal, so the scalar measurements are taken one after the other: that is
  // the batch update x += P H^T S^-1 (z - H x), P -= P H^T S^-1 H P with S = H P H^T + R (sequential
  // processing of uncorrelated measurements), without S.  Every row h of H is a selection or a difference of
  // two states (rows per leg i: relative position 3i.. = foot - body position, velocity 12 + 3i.. = -v,
  // height 24 + i = foot z), so P h is a column of P or the difference of two.  The four legs' readings of
  // the same -v_c are one reading of it, their inverse-variance-weighted mean with variance 1 / sum(1 / r):
  // the same information, three updates instead of twelve.
  for (int i = 0; i < kLegs; ++i)
    for (int c = 0; c < 3; ++c)
      if (!correct(6 + 3 * i + c, c, z(3 * i + c), r_diag(3 * i + c))) return restore(x_before, P_before);
  for (int c = 0; c < 3; ++c) {
    double info = 0.0, weighted = 0.0;
    for (int i = 0; i < kLegs; ++i) {
      info += 1.0 / r_diag(12 + 3 * i + c);
      weighted += z(12 + 3 * i + c) / r_diag(12 + 3 * i + c);
    }
    if (!correct(-1, 3 + c, weighted / info, 1.0 / info)) return restore(x_before, P_before);
  }
  for (int i = 0; i < kLegs; ++i)
    if (!correct(6 + 3 * i + 2, -1, z(24 + i), r_diag(24 + i))) return restore(x_before, P_before);
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return true;
}

}  // namespace cheetah
