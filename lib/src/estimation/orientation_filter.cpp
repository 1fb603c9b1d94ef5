#include "estimation/orientation_filter.h"

#include <algorithm>
#include <cmath>

namespace cheetah {
namespace {

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

// exp of a rotation vector as a quaternion.
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z()).normalized();
  const Eigen::Vector3d axis = theta / a;
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, axis));
}

}  // namespace

Eigen::Vector3d rpy_from_quat(const Eigen::Quaterniond& qn) {
  const Eigen::Quaterniond q = qn.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

OrientationFilter::OrientationFilter(const OrientationFilterParams& params) : params_(params) {}

void OrientationFilter::reset(const Eigen::Quaterniond& quat_WB) {
  q_WB_ = quat_WB.normalized();
  bias_.setZero();
  omega_B_.setZero();
}

bool OrientationFilter::reset_from_accel(const Eigen::Vector3d& a_B) {
  if (!finite3(a_B) || a_B.norm() < 1e-3) return false;
  const Eigen::Vector3d up_B = a_B.normalized();  // at rest the specific force points up
  const double roll = std::atan2(up_B.y(), up_B.z());
  const double pitch = std::atan2(-up_B.x(), std::hypot(up_B.y(), up_B.z()));
  reset(Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())));
  return true;
}

bool OrientationFilter::update(double dt, const Eigen::Vector3d& omega_B, const Eigen::Vector3d& accel_meas_B,
                               const Eigen::Quaterniond* quat_WB_imu, const Eigen::Vector3d* a_lin_W) {
  if (a_lin_W && !a_lin_W->allFinite()) return false;
  const Eigen::Vector3d accel_B =
      a_lin_W ? Eigen::Vector3d(accel_meas_B - q_WB_.conjugate() * *a_lin_W) : accel_meas_B;
  if (!(dt > 0.0) || !std::isfinite(dt) || !finite3(omega_B) || !finite3(accel_B)) return false;
  if (params_.use_imu_quaternion) {
    if (!quat_WB_imu || !quat_WB_imu->coeffs().allFinite() || quat_WB_imu->norm() < 1e-6) return false;
    q_WB_ = quat_WB_imu->normalized();
    omega_B_ = omega_B;
    kappa_ = 0.0;
    return true;
  }
  const double g = params_.gravity;
  const double a_norm = accel_B.norm();
  const double a_meas_norm = accel_meas_B.norm();  // the gate (2.13) looks at the raw reading
  Eigen::Vector3d omega_corr = Eigen::Vector3d::Zero();
  kappa_ = 0.0;
  if (a_norm > 1e-6) {
    kappa_ = params_.kappa_ref * std::max(std::min(1.0, 1.0 - std::fabs(a_meas_norm - g) / g), 0.0);  // (2.13)
    const Eigen::Vector3d up_est_B = q_WB_.conjugate() * Eigen::Vector3d::UnitZ();
    omega_corr = (accel_B / a_norm).cross(up_est_B);  // (2.12)
  }
  if (params_.bias_gain > 0.0 && params_.kappa_ref > 0.0) {
    bias_ -= params_.bias_gain * (kappa_ / params_.kappa_ref) * omega_corr * dt;
    bias_ = bias_.cwiseMax(-params_.max_bias).cwiseMin(params_.max_bias);
  }
  omega_B_ = omega_B - bias_;
  q_WB_ = (q_WB_ * quat_exp((omega_B_ + kappa_ * omega_corr) * dt)).normalized();  // (2.11)
  return true;
}

Eigen::Vector3d OrientationFilter::rpy() const { return rpy_from_quat(q_WB_); }

}  // namespace cheetah
