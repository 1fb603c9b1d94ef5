#include "legctl/leg_dynamics.h"

#include <cmath>

namespace cheetah {

void leg_link_coms_hip(const LegParams& leg, const Eigen::Vector3d& q, Eigen::Vector3d com[3]) {
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d R1 = R0 * Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d R2 = R1 * Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d o1 = R0 * Eigen::Vector3d(0.0, leg.side * leg.l_abad, 0.0);
  const Eigen::Vector3d o2 = o1 + R1 * Eigen::Vector3d(0.0, leg.side * leg.knee_y_offset, -leg.l_hip);
  com[0] = R0 * leg.abad.com;
  com[1] = o1 + R1 * leg.thigh.com;
  com[2] = o2 + R2 * leg.shank.com;
}

double leg_potential_energy(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& g_B) {
  Eigen::Vector3d c[3];
  leg_link_coms_hip(leg, q, c);
  return -(leg.abad.mass * g_B.dot(c[0]) + leg.thigh.mass * g_B.dot(c[1]) + leg.shank.mass * g_B.dot(c[2]));
}

Eigen::Vector3d leg_gravity_torque(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& g_B) {
  const double h = 1e-6;
  Eigen::Vector3d G;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    G[j] = (leg_potential_energy(leg, qp, g_B) - leg_potential_energy(leg, qm, g_B)) / (2.0 * h);
  }
  return G;
}

namespace {

// dM/dq_k by central differences of leg_mass_matrix.
void mass_matrix_partials(const LegParams& leg, const Eigen::Vector3d& q, Eigen::Matrix3d dM[3]) {
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    dM[k] = (leg_mass_matrix(leg, qp) - leg_mass_matrix(leg, qm)) / (2.0 * h);
  }
}

// 1/2 d/dq_j (qd^T M qd) = 1/2 qd^T dM_j qd.
Eigen::Vector3d energy_gradient(const Eigen::Matrix3d dM[3], const Eigen::Vector3d& qd) {
  Eigen::Vector3d g;
  for (int j = 0; j < 3; ++j) g[j] = 0.5 * qd.dot(dM[j] * qd);
  return g;
}

}  // namespace

Eigen::Vector3d leg_coriolis_torque(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  Eigen::Matrix3d dM[3];
  mass_matrix_partials(leg, q, dM);
  // Mdot qd = sum_k dM_k qd_k qd.
  const Eigen::Matrix3d Mdot = dM[0] * qd[0] + dM[1] * qd[1] + dM[2] * qd[2];
  return Mdot * qd - energy_gradient(dM, qd);
}

Eigen::Vector3d leg_kinetic_energy_gradient(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  Eigen::Matrix3d dM[3];
  mass_matrix_partials(leg, q, dM);
  return energy_gradient(dM, qd);
}

Eigen::Vector3d leg_joint_friction(const LegParams& leg, const Eigen::Vector3d& qd, double friction_speed_rad_s) {
  Eigen::Vector3d f;
  for (int j = 0; j < 3; ++j)
    f[j] = leg.damping[j] * qd[j] + leg.dry_friction[j] * std::tanh(qd[j] / friction_speed_rad_s);
  return f;
}

}  // namespace cheetah
