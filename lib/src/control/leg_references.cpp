#include "control/leg_references.h"

#include <algorithm>
#include <cmath>


namespace cheetah::control {

// A foot trajectory point (world frame) as the leg controller's swing reference, relative to the moving body.
LegReference LegReferenceStage::swing_reference(const StateEstimate& est, const Eigen::Vector3d& p_W,
                                                const Eigen::Vector3d& v_W, const Eigen::Vector3d& a_W) const {
  const Eigen::Matrix3d Rt = est.R_WB.transpose();
  LegReference ref;
  ref.mode = LegMode::kSwing;
  ref.p_ref_B = Rt * (p_W - est.p_W);
  ref.v_ref_B = Rt * (v_W - est.v_W) - est.omega_B.cross(ref.p_ref_B);
  ref.a_ref_B = Rt * a_W;
  return ref;
}

int LegReferenceStage::partner(int i) const {
  const LegParams& a = model_.legs[i];
  for (int j = 0; j < model_.num_legs(); ++j) {
    const LegParams& b = model_.legs[j];
    if (j != i && b.side == -a.side && std::abs(b.hip_B.x() - a.hip_B.x()) < 1e-6) return j;
  }
  return -1;
}

Eigen::Vector3d LegReferenceStage::keep_apart(int i, const Eigen::Vector3d& footstep_W,
                                              const StateEstimate& est) const {
  const int j = partner(i);
  if (j < 0 || cfg_.min_foot_gap_m <= 0.0) return footstep_W;
  // The body's lateral axis in the ground plane (yaw only), pointing to leg i's side.
  const Eigen::Vector3d y_W = est.R_WB.col(1);
  Eigen::Vector3d lat(y_W.x(), y_W.y(), 0.0);
  if (lat.norm() < 1e-6) return footstep_W;
  lat *= model_.legs[i].side / lat.norm();
  const double gap = (footstep_W - est.foot_W[j]).dot(lat);
  if (gap >= cfg_.min_foot_gap_m) return footstep_W;
  return footstep_W + (cfg_.min_foot_gap_m - gap) * lat;
}

LegReference LegReferenceStage::reference(int i, const ContactDecision& c, const LegTarget& target,
                                          const LegSchedule& ls, const StateEstimate& est,
                                          const Eigen::Vector3d& q) {
  const LegParams& leg = model_.legs[i];
  LegReference ref;
  if (!c.late[i]) seeking_[i] = false;
  if (c.stance[i] || c.early[i]) {
    // The ground force, plus joint damping towards the motion of a foot that stays put (not towards rest,
    // which would brake the robot with a force the NLP does not know about).
    ref.mode = LegMode::kStance;
    ref.f_grf_B = est.R_WB.transpose() * target.f_W;
    const Eigen::Vector3d p_foot_B = foot_position_body(leg, q);
    ref.v_ref_B = -(est.R_WB.transpose() * est.v_W) - est.omega_B.cross(p_foot_B);
    // An early-contact foot resumes its swing trajectory if it loses the ground again.
    if (c.stance[i]) was_stance_[i] = true;
  } else if (c.late[i]) {
    // Its next swing starts from wherever it is.
    if (!seeking_[i]) seek_from_W_[i] = est.foot_W[i];
    seeking_[i] = true;
    const double depth = std::min(cfg_.seek_depth_m, cfg_.seek_speed_mps * est.events[i].time_in_event_s);
    const bool reaching = depth < cfg_.seek_depth_m;
    const Eigen::Vector3d v_W(0, 0, reaching ? -cfg_.seek_speed_mps : 0.0);
    ref = swing_reference(est, seek_from_W_[i] - Eigen::Vector3d(0, 0, depth), v_W, Eigen::Vector3d::Zero());
    was_stance_[i] = true;
  } else {
    const Eigen::Vector3d target_W = keep_apart(i, target.footstep_W, est) + Eigen::Vector3d(0, 0, leg.foot_radius);
    if (was_stance_[i]) {
      swing_[i].set(est.foot_W[i], target_W, cfg_.swing_height_m, std::max(0.05, ls.swing_duration_s));
      was_stance_[i] = false;
    } else {
      swing_[i].set_target(target_W);
    }
    const SwingSample sw = swing_[i].at(ls.subphase);
    ref = swing_reference(est, sw.p, sw.v, sw.a);
  }
  return ref;
}

}  // namespace cheetah::control
