#include "rpc/tracking_feedback.h"

#include <algorithm>
#include <cmath>

#include "rpc/rpc_plan.h"

namespace cheetah::rpc {
namespace {

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace

Eigen::Vector3d project_to_pyramid(const Eigen::Vector3d& f, double mu, double f_z_min, double f_z_max) {
  Eigen::Vector3d out = f;
  out.z() = std::min(std::max(out.z(), f_z_min), f_z_max);
  const double lim = mu * out.z();
  out.x() = std::min(std::max(out.x(), -lim), lim);
  out.y() = std::min(std::max(out.y(), -lim), lim);
  return out;
}

bool add_tracking_feedback(const StateVec& xp, const StateVec& x_hat, const RpcPhysics& physics,
                           const TrackingGains& g, int num_legs, const uint8_t* stance,
                           const Eigen::Vector3d* p_foot_W, Eigen::Vector3d* f_W) {
  if (!g.enabled() || !xp.allFinite() || !x_hat.allFinite()) return false;
  constexpr int kMax = kPlanMaxLegs;
  int legs[kMax];
  int n = 0;
  for (int i = 0; i < num_legs && i < kMax; ++i)
    if (stance[i]) legs[n++] = i;
  if (n == 0) return false;

  const Eigen::Vector3d e_p = xp.segment<3>(0) - x_hat.segment<3>(0);
  Eigen::Vector3d e_th = xp.segment<3>(3) - x_hat.segment<3>(3);
  for (int j = 0; j < 3; ++j) e_th[j] = wrap_angle(e_th[j]);
  const Eigen::Vector3d e_v = xp.segment<3>(6) - x_hat.segment<3>(6);
  const Eigen::Vector3d e_w = xp.segment<3>(9) - x_hat.segment<3>(9);

  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = physics.mass * (g.kp_p.cwiseProduct(e_p) + g.kd_v.cwiseProduct(e_v));
  const double c = std::cos(x_hat[5]), s = std::sin(x_hat[5]);
  Eigen::Matrix3d Rz;
  Rz << c, -s, 0, s, c, 0, 0, 0, 1;
  w.tail<3>() = Rz * (physics.inertia_B * (g.kp_theta.cwiseProduct(e_th) + g.kd_rate.cwiseProduct(e_w)));

  // Damped least squares: df = A^T (A A^T + lambda I)^-1 w, A = [I ...; [r_i x] ...] (6 x 3n).
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3 * kMax> A(6, 3 * n);
  const Eigen::Vector3d p = x_hat.segment<3>(0);
  for (int k = 0; k < n; ++k) {
    A.block<3, 3>(0, 3 * k).setIdentity();
    A.block<3, 3>(3, 3 * k) = skew(p_foot_W[legs[k]] - p);
  }
  Eigen::Matrix<double, 6, 6> AAt = A * A.transpose();
  AAt.diagonal().array() += g.damping * std::max(1.0, AAt.diagonal().maxCoeff());
  const Eigen::Matrix<double, 6, 1> y = AAt.ldlt().solve(w);
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kMax, 1> df = A.transpose() * y;
  if (!df.allFinite()) return false;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d d = df.segment<3>(3 * k);
    if (d.norm() > g.max_correction_N) d *= g.max_correction_N / d.norm();
    const int i = legs[k];
    f_W[i] = project_to_pyramid(f_W[i] + d, physics.mu, physics.f_z_min, physics.f_z_max);
  }
  return true;
}

}  // namespace cheetah::rpc
