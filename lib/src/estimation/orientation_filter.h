// Orientation filter (thesis 2.11-2.13): gyro integration, de-drifted towards gravity by the accelerometer.
//
//   R_dot = R [omega_B - b + kappa omega_corr]x                        (2.11), b the gyro bias estimate
//   omega_corr = a_B / |a_B| x R^T e_z                                  (2.12)
//   kappa = kappa_ref max(min(1, 1 - | |a_B| - g | / g), 0)             (2.13)
//   b_dot = -bias_gain * (kappa / kappa_ref) omega_corr                 (integral term, Mahony-style)
//
// With the correction alone a constant gyro bias b leaves a steady tilt error of about |b| / kappa (0.1 rad for
// the thesis' kappa_ref = 0.1 and b = 0.01 rad/s); the bias integrator removes it.  Set bias_gain = 0 for the
// thesis' filter as written.  Yaw is not observable from the accelerometer and drifts with the z gyro bias.
//
// Alternatively the IMU's own quaternion can be taken (use_imu_quaternion): then update() copies it.
// Integration uses the exact exponential of the constant rate over dt (quaternion), renormalised.
#pragma once

#include <Eigen/Dense>

namespace cheetah {

struct OrientationFilterParams {
  double kappa_ref = 2.0;        // correction gain at rest [1/s] (thesis: 0.1, see above)
  double bias_gain = 1.0;        // gyro bias integrator gain [1/s^2]; 0 disables
  double max_bias = 0.1;         // |b| clamp per axis [rad/s]
  double gravity = 9.81;         // [m/s^2]
  bool use_imu_quaternion = false;
};

class OrientationFilter {
 public:
  explicit OrientationFilter(const OrientationFilterParams& params = {});

  // Starts from a known orientation (bias estimate zeroed).
  void reset(const Eigen::Quaterniond& quat_WB);
  // Starts level in yaw from the gravity direction of one accelerometer sample (specific force, body frame).
  // Returns false (and keeps the state) when the sample is not finite or near zero.
  bool reset_from_accel(const Eigen::Vector3d& accel_B);

  // One step of dt [s] with the gyro rate omega_B [rad/s] and accelerometer specific force accel_B [m/s^2];
  // quat_WB_imu is used when use_imu_quaternion is set (w, x, y, z; normalised here).
  // Returns false and leaves the state unchanged on a non-finite input or dt <= 0.
  // a_lin_W, when given, is a known linear acceleration of the body [m/s^2, world]; it is removed from the
  // accelerometer reading before (2.12)-(2.13) so that only gravity de-drifts the tilt.
  bool update(double dt, const Eigen::Vector3d& omega_B, const Eigen::Vector3d& accel_B,
              const Eigen::Quaterniond* quat_WB_imu = nullptr, const Eigen::Vector3d* a_lin_W = nullptr);

  const Eigen::Quaterniond& quat_WB() const { return q_WB_; }
  Eigen::Matrix3d R_WB() const { return q_WB_.toRotationMatrix(); }
  // Gyro rate with the bias estimate removed [rad/s].
  const Eigen::Vector3d& omega_B() const { return omega_B_; }
  const Eigen::Vector3d& gyro_bias() const { return bias_; }
  double kappa() const { return kappa_; }
  // Roll, pitch, yaw (ZYX Euler) [rad].
  Eigen::Vector3d rpy() const;

 private:
  OrientationFilterParams params_;
  Eigen::Quaterniond q_WB_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B_ = Eigen::Vector3d::Zero();
  double kappa_ = 0.0;
};

// ZYX roll, pitch, yaw of a rotation [rad].
Eigen::Vector3d rpy_from_quat(const Eigen::Quaterniond& q);

}  // namespace cheetah
