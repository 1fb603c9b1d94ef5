#include "heuristics/heuristics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gait/gait_table.h"

namespace cheetah::heuristics {

Eigen::Matrix3d rotation_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d rotation_yaw(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Eigen::Vector3d hip_centred_step(const Eigen::Vector3d& rpy, const Eigen::Vector3d& hip_B) {
  return ground_projection(rotation_rpy(rpy) * hip_B);
}

Eigen::Vector3d capture_point_step(double p_z, double gravity, const Eigen::Vector3d& pdot_W,
                                   const Eigen::Vector3d& pdot_des_W, double gain) {
  const double t = std::sqrt(std::max(p_z, 0.0) / std::abs(gravity));
  return ground_projection(gain * t * (pdot_W - pdot_des_W));
}

Eigen::Vector3d impulse_scaling_force(double mass, double gravity, double xi, int num_stance) {
  if (num_stance <= 0) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(0.0, 0.0, mass * std::abs(gravity) * xi / num_stance);
}

double gait_impulse_factor(const GaitDef& gait) {
  if (gait.is_static() || gait.switching_phase >= 1.0) return 1.0;
  // Stance of leg i, in overall phase Phi_0: [-o_i, -o_i + s] mod 1.  Collect all interval ends, then test the
  // midpoint of every elementary interval for "some foot in stance".
  auto wrap = [](double x) { return x - std::floor(x); };
  std::vector<double> ev = {0.0, 1.0};
  for (int i = 0; i < gait.num_legs; ++i) {
    const double o = gait.offset[i];
    ev.push_back(wrap(-o));
    ev.push_back(wrap(-o + gait.switching_phase));
  }
  std::sort(ev.begin(), ev.end());
  double contact = 0.0;
  for (std::size_t j = 0; j + 1 < ev.size(); ++j) {
    const double a = ev[j], b = ev[j + 1];
    if (b - a <= 0.0) continue;
    const double mid = 0.5 * (a + b);
    bool any = false;
    for (int i = 0; i < gait.num_legs; ++i) any = any || wrap(mid + gait.offset[i]) < gait.switching_phase;
    if (any) contact += b - a;
  }
  return contact > 0.0 ? 1.0 / contact : 1.0;
}

Eigen::Vector3d centripetal_force(double mass, const Eigen::Vector3d& thetadot, const Eigen::Vector3d& pdot_W) {
  return mass * thetadot.cross(pdot_W);
}

Eigen::Vector3d translational_step(const HeuristicParams& p, const Eigen::Vector3d& pdot_H) {
  return ground_projection(p.step_trans_a1.cwiseProduct(pdot_H) + p.step_trans_a0);
}

Eigen::Vector3d in_place_turning_step(const HeuristicParams& p, double yawdot, const Eigen::Vector3d& hip_B) {
  const Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ().cross(ground_projection(hip_B));
  return ground_projection(p.step_turn_gain * yawdot * tangent + p.step_turn_a0);
}

Eigen::Vector3d high_speed_turning_step(const HeuristicParams& p, const Eigen::Vector3d& pdot_H, double yawdot) {
  const Eigen::Vector3d cross(pdot_H.y() * yawdot, -pdot_H.x() * yawdot, 0.0);
  return ground_projection(p.step_highspeed_a1.cwiseProduct(cross) + p.step_highspeed_a0);
}

Eigen::Vector2d orientation_compensation(const HeuristicParams& p, const Eigen::Vector3d& pdot_H) {
  return Eigen::Vector2d(p.orient_a1[0] * pdot_H.y() + p.orient_a0[0], p.orient_a1[1] * pdot_H.x() + p.orient_a0[1]);
}

Eigen::Vector2d periodic_orientation(const HeuristicParams& p, double phase) {
  return Eigen::Vector2d(p.periodic_b[0] * std::sin(p.periodic_c[0] * phase + p.periodic_d[0]),
                         p.periodic_b[1] * std::sin(p.periodic_c[1] * phase + p.periodic_d[1]));
}

double height_compensation(const HeuristicParams& p, double v) {
  return p.height_a2 * v * v + p.height_a1 * v + p.height_a0;
}

}  // namespace cheetah::heuristics
