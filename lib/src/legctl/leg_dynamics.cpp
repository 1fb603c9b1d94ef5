#include "legctl/leg_dynamics.h"

#include <cmath>

namespace cheetah {

void leg_link_coms_hip(const LegParams& leg, const Eigen::Vector3d& q, Eigen::Vector3d com[3]) {
  const LegLinkFrames f = leg_link_frames(leg, q);
  for (int i = 0; i < 3; ++i) com[i] = f.com[i];
}

double leg_potential_energy(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& g_B) {
  Eigen::Vector3d c[3];
  leg_link_coms_hip(leg, q, c);
  return -(leg.abad.mass * g_B.dot(c[0]) + leg.thigh.mass * g_B.dot(c[1]) + leg.shank.mass * g_B.dot(c[2]));
}

Eigen::Vector3d leg_gravity_torque(const LegParams& leg, const LegLinkFrames& f, const Eigen::Vector3d& g_B) {
  // dU/dq = -sum_i m_i Jv_i^T g: the centre of mass of link i moves at Jv_i per unit joint rate.
  const LinkInertia* links[3] = {&leg.abad, &leg.thigh, &leg.shank};
  Eigen::Vector3d G = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) G.noalias() -= links[i]->mass * (f.Jv[i].transpose() * g_B);
  return G;
}

Eigen::Vector3d leg_gravity_torque(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& g_B) {
  return leg_gravity_torque(leg, leg_link_frames(leg, q), g_B);
}

// With v_i = Jv_i qd, w_i = Jw_i qd the velocity of link i's centre of mass and the link's angular velocity,
// M qd = sum_i m_i Jv_i^T v_i + Jw_i^T I_i w_i.  Moving at qd, everything distal to joint k turns at qd_k about
// a_k, so (w_j = sum_{k<=j} a_k qd_k the angular velocity of link j, w_-1 = 0)
//   d/dt Jv_i[:, j] = w_j x Jv_i[:, j] + a_j x sum_{j<k<=i} Jv_i[:, k] qd_k,   d/dt Jw_i[:, j] = w_{j-1} x a_j,
//   d/dt I_i = [w_i]x I_i - I_i [w_i]x,
// and Mdot qd = sum_i m_i (Jv_i'^T v_i + Jv_i^T Jv_i' qd) + Jw_i'^T I_i w_i + Jw_i^T (w_i x I_i w_i + I_i Jw_i' qd).
Eigen::Vector3d leg_coriolis_torque(const LegParams& leg, const LegLinkFrames& f, const Eigen::Vector3d& qd) {
  const LinkInertia* links[3] = {&leg.abad, &leg.thigh, &leg.shank};
  Eigen::Vector3d w_link[3];
  for (int j = 0; j < 3; ++j) w_link[j] = (j > 0 ? w_link[j - 1] : Eigen::Vector3d::Zero()) + f.axis[j] * qd[j];
  Eigen::Vector3d Mdot_qd = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix3d dJv = Eigen::Matrix3d::Zero(), dJw = Eigen::Matrix3d::Zero();
    Eigen::Vector3d v_distal = Eigen::Vector3d::Zero();  // sum_{j<k<=i} Jv_i[:, k] qd_k
    for (int j = i; j >= 0; --j) {
      dJv.col(j) = w_link[j].cross(f.Jv[i].col(j)) + f.axis[j].cross(v_distal);
      if (j > 0) dJw.col(j) = w_link[j - 1].cross(f.axis[j]);
      v_distal += f.Jv[i].col(j) * qd[j];
    }
    const Eigen::Vector3d v = f.Jv[i] * qd, w = f.Jw[i] * qd, Iw = f.I[i] * w;
    Mdot_qd += links[i]->mass * (dJv.transpose() * v + f.Jv[i].transpose() * (dJv * qd)) + dJw.transpose() * Iw +
               f.Jw[i].transpose() * (w.cross(Iw) + f.I[i] * (dJw * qd));
  }
  return Mdot_qd - leg_kinetic_energy_gradient(leg, f, qd);
}

Eigen::Vector3d leg_coriolis_torque(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  return leg_coriolis_torque(leg, leg_link_frames(leg, q), qd);
}

// T = sum_i 1/2 m_i |v_i|^2 + 1/2 w_i . I_i w_i (v_i, w_i as above).  As q_k changes, everything distal to joint
// k turns about a_k; for k <= i (link i does not move with the joints beyond it)
//   dv_i/dq_k = a_k x sum_{j>=k} Jv_i[:, j] qd_j + (sum_{j<k} a_j qd_j) x Jv_i[:, k],
//   dw_i/dq_k = a_k x sum_{j>k} a_j qd_j,   dI_i/dq_k = [a_k]x I_i - I_i [a_k]x,
// so dT/dq_k = sum_i m_i v_i . dv_i + (I_i w_i) . dw_i + w_i . (a_k x I_i w_i).
Eigen::Vector3d leg_kinetic_energy_gradient(const LegParams& leg, const LegLinkFrames& f, const Eigen::Vector3d& qd) {
  const LinkInertia* links[3] = {&leg.abad, &leg.thigh, &leg.shank};
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = f.Jv[i] * qd, w = f.Jw[i] * qd, Iw = f.I[i] * w;
    Eigen::Vector3d w_proximal = Eigen::Vector3d::Zero();  // sum_{j<k} a_j qd_j
    for (int k = 0; k <= i; ++k) {
      Eigen::Vector3d v_from_k = Eigen::Vector3d::Zero(), w_distal = Eigen::Vector3d::Zero();
      for (int j = k; j <= i; ++j) {
        v_from_k += f.Jv[i].col(j) * qd[j];
        if (j > k) w_distal += f.axis[j] * qd[j];
      }
      const Eigen::Vector3d dv = f.axis[k].cross(v_from_k) + w_proximal.cross(f.Jv[i].col(k));
      g[k] += links[i]->mass * v.dot(dv) + Iw.dot(f.axis[k].cross(w_distal)) + w.dot(f.axis[k].cross(Iw));
      w_proximal += f.axis[k] * qd[k];
    }
  }
  return g;
}

Eigen::Vector3d leg_kinetic_energy_gradient(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  return leg_kinetic_energy_gradient(leg, leg_link_frames(leg, q), qd);
}

Eigen::Vector3d leg_joint_friction(const LegParams& leg, const Eigen::Vector3d& qd, double friction_speed_rad_s) {
  Eigen::Vector3d f;
  for (int j = 0; j < 3; ++j)
    f[j] = leg.damping[j] * qd[j] + leg.dry_friction[j] * std::tanh(qd[j] / friction_speed_rad_s);
  return f;
}

}  // namespace cheetah
