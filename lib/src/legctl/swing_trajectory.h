// Swing-foot trajectory from lift-off to the target footstep with an apex height (thesis §2.3.2).
//
// Horizontal: cubic Bezier with control points (p0, p0, pf, pf), i.e. p0 + (pf - p0) b(s), b = 3s^2 - 2s^3.
// Vertical: two cubic Bezier halves: p0.z -> apex on s in [0, 1/2], apex -> pf.z on [1/2, 1], with
// apex = max(p0.z, pf.z) + apex_height.  Velocity is zero at lift-off, at the apex (vertically) and at touchdown.
// s = t / T in [0, 1] (clamped).  Frame-agnostic: give p0 / pf in the frame you control in (the thesis uses
// the hip frame; the controller's feed-forward wants the body frame).  Moving the target mid-swing moves the
// reference by (pf_new - pf_old) b(s).
#pragma once

#include <Eigen/Dense>

namespace cheetah {

struct SwingSample {
  Eigen::Vector3d p, v, a;  // [m], [m/s], [m/s^2]
};

class SwingTrajectory {
 public:
  // Throws std::invalid_argument for non-finite points, apex_height < 0 or duration <= 0.
  void set(const Eigen::Vector3d& p0, const Eigen::Vector3d& pf, double apex_height_m, double duration_s);
  void set_target(const Eigen::Vector3d& pf);  // new footstep, same lift-off and timing
  // At phase s = t / T (clamped to [0, 1]).
  SwingSample at(double s) const;
  double duration_s() const { return T_; }
  const Eigen::Vector3d& start() const { return p0_; }
  const Eigen::Vector3d& target() const { return pf_; }
  double apex_z() const;

 private:
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero(), pf_ = Eigen::Vector3d::Zero();
  double h_ = 0.0, T_ = 1.0;
};

}  // namespace cheetah
