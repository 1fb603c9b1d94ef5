#include "legctl/swing_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cheetah {
namespace {

// Cubic Bezier (x0, x0, x1, x1) on u in [0, 1]: value, d/du, d2/du2.
void bezier(double x0, double x1, double u, double* x, double* dx, double* ddx) {
  const double d = x1 - x0;
  *x = x0 + d * u * u * (3.0 - 2.0 * u);
  *dx = d * 6.0 * u * (1.0 - u);
  *ddx = d * (6.0 - 12.0 * u);
}

}  // namespace

void SwingTrajectory::set(const Eigen::Vector3d& p0, const Eigen::Vector3d& pf, double apex_height_m,
                          double duration_s) {
  if (!p0.allFinite() || !pf.allFinite()) throw std::invalid_argument("SwingTrajectory: non-finite point");
  if (!(apex_height_m >= 0.0) || !std::isfinite(apex_height_m))
    throw std::invalid_argument("SwingTrajectory: apex height must be finite and >= 0");
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw std::invalid_argument("SwingTrajectory: duration must be finite and > 0");
  p0_ = p0;
  pf_ = pf;
  h_ = apex_height_m;
  T_ = duration_s;
}

void SwingTrajectory::set_target(const Eigen::Vector3d& pf) {
  if (!pf.allFinite()) throw std::invalid_argument("SwingTrajectory: non-finite target");
  pf_ = pf;
}

double SwingTrajectory::apex_z() const { return std::max(p0_.z(), pf_.z()) + h_; }

SwingSample SwingTrajectory::at(double s) const {
  s = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0);
  SwingSample out;
  const double inv_T = 1.0 / T_;
  for (int k = 0; k < 2; ++k) {
    double x, dx, ddx;
    bezier(p0_[k], pf_[k], s, &x, &dx, &ddx);
    out.p[k] = x;
    out.v[k] = dx * inv_T;
    out.a[k] = ddx * inv_T * inv_T;
  }
  double z, dz, ddz;
  const double apex = apex_z();
  if (s < 0.5)
    bezier(p0_.z(), apex, 2.0 * s, &z, &dz, &ddz);
  else
    bezier(apex, pf_.z(), 2.0 * s - 1.0, &z, &dz, &ddz);
  out.p.z() = z;
  out.v.z() = dz * 2.0 * inv_T;
  out.a.z() = ddz * 4.0 * inv_T * inv_T;
  return out;
}

}  // namespace cheetah
