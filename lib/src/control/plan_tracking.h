// Plan tracking between RPC solutions: a feedback wrench on top of the plan's ground forces.
//
// The RPC's forces are open loop between solutions: a plan computed from the state predicted at its start
// is played back for one solve period, so with 20-50 ms solves the body drifts from the planned trajectory
// with nothing correcting it until the next plan arrives (thesis 5.6: stable over 40 Hz, unstable below
// 20 Hz on Cheetah 3; the smaller Mini Cheetah has faster dynamics).  At the control rate this adds
//   dF = m (Kp_p e_p + Kd_p e_v),      dT = Rz(psi) I_B (Kp_th e_th + Kd_th e_thdot)
// with e = x_plan(t) - x_hat (the same simplified body model as the NLP, 3.4-3.6), distributed over the
// stance feet by damped least squares on [I ...; [r_i x] ...] df = [dF; dT], then projected back into the
// friction pyramid and the normal-force bounds the NLP uses.  (Roll about the line through a trot's diagonal
// pair cannot be corrected by that pair's forces; least squares does what the pair can.  Moving the swing
// footsteps by a capture-point term on the velocity error was tried as well and made no difference.)  The plan stays the feed-forward; with zero
// gains this is the identity.
#pragma once

#include <Eigen/Dense>

#include "rpc/rpc_plan.h"
#include "rpc/rpc_problem.h"
#include "rpc/tracking_feedback.h"

namespace cheetah::control {

// The gains and the wrench distribution live in rpc/tracking_feedback.h: the solver's delay compensation
// predicts the same correction over the delay.
using PlanTrackingGains = rpc::TrackingGains;
using rpc::project_to_pyramid;

// Corrects f_W[i] of the feet with stance[i] set (foot contact points p_foot_W, the state x_hat in the NLP's
// coordinates: p, roll-pitch-yaw, v, heading-frame rates).  Returns false, leaving f_W untouched, when the
// plan has no state for t or fewer than one foot is in stance.
bool track_plan(const rpc::RpcPlan& plan, double t, const rpc::StateVec& x_hat, const rpc::RpcPhysics& physics,
                const PlanTrackingGains& gains, int num_legs, const uint8_t* stance,
                const Eigen::Vector3d* p_foot_W, Eigen::Vector3d* f_W);
// The same towards a given target state (the controller uses the heuristic reference when no plan covers
// now: the heuristic forces then get the same feedback).
bool track_state(const rpc::StateVec& x_target, const rpc::StateVec& x_hat, const rpc::RpcPhysics& physics,
                 const PlanTrackingGains& gains, int num_legs, const uint8_t* stance,
                 const Eigen::Vector3d* p_foot_W, Eigen::Vector3d* f_W);

}  // namespace cheetah::control
