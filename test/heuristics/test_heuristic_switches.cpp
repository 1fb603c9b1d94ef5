// The heuristic switches (HeuristicParams::enabled) as the RPC problem builder applies them: a heuristic that
// is off contributes nothing and leaves every other term as it was; with none on the references are the
// thesis' base case (4.20): feet under the hips, level body at the commanded height.
#include <gtest/gtest.h>

#include <cmath>

#include "heuristics/heuristics.h"
#include "rpc/problem_builder.h"

using namespace cheetah;
using namespace cheetah::rpc;
namespace h = cheetah::heuristics;

namespace {

constexpr Heuristic kFootstep[] = {Heuristic::kTranslationalStepping, Heuristic::kInPlaceTurning,
                                   Heuristic::kHighSpeedTurning, Heuristic::kCapturePoint};
constexpr Heuristic kBody[] = {Heuristic::kOrientationCompensation, Heuristic::kPeriodicOrientation,
                               Heuristic::kHeightCompensation};

RpcBuilderContext context(HeuristicSet on = HeuristicSet::all()) {
  HeuristicParams hp = load_heuristic_params("config/heuristics/mini_cheetah.yaml");
  hp.enabled = on;
  RpcBuilderContext c = make_builder_context(load_robot_model("config/robots/mini_cheetah.yaml"),
                                             load_rpc_config("config/rpc/rpc.yaml"), hp);
  c.physics.ground_z = 0.02;
  return c;
}

// A trot at speed while turning, slower than commanded (a capture-point term), on a raised ground, with a
// non-zero height offset in the file (so that every heuristic has something to contribute).
RpcBuildInput moving_input(const RpcBuilderContext& ctx) {
  RpcBuildInput in;
  in.gait = find_gait("trot");
  in.leg_phase = leg_phases(*in.gait, 0.1);
  in.x.setZero();
  in.x << 0.3, -0.2, 0.30, 0.01, -0.02, 0.4, 0.9, 0.5, 0.0, 0.0, 0.0, 0.6;
  const Eigen::Matrix3d Rz = h::rotation_yaw(0.4);
  for (const auto& hip : ctx.physics.hip_B) {
    const Eigen::Vector3d p = in.x.head<3>() + Rz * hip;
    in.p_foot_W.push_back(Eigen::Vector3d(p.x(), p.y(), 0.02));
  }
  in.command.v_des_B = Eigen::Vector3d(1.2, 0.3, 0.0);
  in.command.yaw_rate_des = 0.8;
  in.command.height_des = 0.28;
  in.ground_z = 0.02;
  return in;
}

// The term heuristic `k` adds to leg `leg`'s footstep at touchdown state x_td (world frame), written out
// from the Appendix C forms as problem_builder.cpp composes them.
Eigen::Vector3d footstep_term(const RpcBuilderContext& ctx, Heuristic k, int leg, const StateVec& x_td,
                              const StateVec& x_now, const StateVec& x_ref_now, double ground_z) {
  const HeuristicParams& hp = ctx.heuristics;
  const Eigen::Matrix3d Rz = h::rotation_yaw(x_td[5]);
  const Eigen::Vector3d v_H = Rz.transpose() * x_td.segment<3>(6);
  switch (k) {
    case Heuristic::kTranslationalStepping: return Rz * h::translational_step(hp, v_H);
    case Heuristic::kInPlaceTurning: return Rz * h::in_place_turning_step(hp, x_td[11], ctx.physics.hip_B[leg]);
    case Heuristic::kHighSpeedTurning: return Rz * h::high_speed_turning_step(hp, v_H, x_td[11]);
    case Heuristic::kCapturePoint:
      return h::capture_point_step(x_now[2] - ground_z, ctx.physics.gravity, x_now.segment<3>(6),
                                   x_ref_now.segment<3>(6), hp.capture_point_gain);
    default: return Eigen::Vector3d::Zero();
  }
}

// Scrambles the parameters (a0 offsets included) of heuristic `k`: when it is off, nothing may change.
void scramble(HeuristicParams* p, Heuristic k) {
  switch (k) {
    case Heuristic::kTranslationalStepping: p->step_trans_a1 << 3, -2, 1; p->step_trans_a0 << 0.3, -0.1, 0.2; break;
    case Heuristic::kInPlaceTurning: p->step_turn_gain = 7; p->step_turn_a0 << -0.2, 0.4, 0.1; break;
    case Heuristic::kHighSpeedTurning: p->step_highspeed_a1 << 5, 4, 3; p->step_highspeed_a0 << 0.1, 0.2, 0.3; break;
    case Heuristic::kCapturePoint: p->capture_point_gain = 9; break;
    case Heuristic::kOrientationCompensation: p->orient_a1 << 2, -3; p->orient_a0 << 0.5, -0.4; break;
    case Heuristic::kPeriodicOrientation: p->periodic_b << 0.5, 0.6; p->periodic_c << 3, 5; p->periodic_d << 1, 2; break;
    case Heuristic::kHeightCompensation: p->height_a2 = 1; p->height_a1 = -2; p->height_a0 = 0.3; break;
    default: break;
  }
}

void expect_same_problem(const RpcProblem& a, const RpcProblem& b, const std::string& what) {
  ASSERT_EQ(a.num_segments(), b.num_segments()) << what;
  for (int k = 0; k < a.num_segments(); ++k) {
    EXPECT_EQ(a.x_ref[k], b.x_ref[k]) << what << " k " << k;
    for (int i = 0; i < a.num_legs; ++i) {
      EXPECT_EQ(a.p_foot_ref_W[k][i], b.p_foot_ref_W[k][i]) << what << " k " << k << " leg " << i;
      EXPECT_EQ(a.f_ref_W[k][i], b.f_ref_W[k][i]) << what << " k " << k << " leg " << i;
    }
  }
}

}  // namespace

TEST(HeuristicSwitches, AnOffHeuristicsParametersChangeNothing) {
  for (int j = 0; j < kNumHeuristics; ++j) {
    const Heuristic k = static_cast<Heuristic>(j);
    const RpcBuilderContext off = context(HeuristicSet::all().with(k, false));
    RpcBuilderContext scrambled = off;
    scramble(&scrambled.heuristics, k);
    const RpcBuildInput in = moving_input(off);
    expect_same_problem(build_rpc_problem(off, in), build_rpc_problem(scrambled, in), heuristic_name(k));
    // ... while with it on, they do (the scramble reaches the builder).
    const RpcBuilderContext on = context();
    RpcBuilderContext on_scrambled = on;
    scramble(&on_scrambled.heuristics, k);
    const RpcProblem a = build_rpc_problem(on, in), b = build_rpc_problem(on_scrambled, in);
    bool differs = false;
    for (int s = 0; s < a.num_segments(); ++s) {
      differs = differs || a.x_ref[s] != b.x_ref[s];
      for (int i = 0; i < a.num_legs; ++i) differs = differs || a.p_foot_ref_W[s][i] != b.p_foot_ref_W[s][i];
    }
    EXPECT_TRUE(differs) << heuristic_name(k);
  }
}

TEST(HeuristicSwitches, EachFootstepHeuristicOffRemovesExactlyItsTerm) {
  const RpcBuilderContext all = context();
  const RpcBuildInput in = moving_input(all);
  const StateVec x_ref_now = reference_state(all, in.x, in.command, in.gait, 0.1, 0.0);
  for (double t_td : {0.0, 0.13, 0.2, 0.41}) {
    const StateVec x_td = reference_state(all, in.x, in.command, in.gait, 0.1, t_td);
    for (Heuristic k : kFootstep) {
      const RpcBuilderContext off = context(HeuristicSet::all().with(k, false));
      for (int leg = 0; leg < 4; ++leg) {
        const Eigen::Vector3d with = heuristic_footstep_W(all, leg, x_td, in.x, x_ref_now, in.ground_z);
        const Eigen::Vector3d without = heuristic_footstep_W(off, leg, x_td, in.x, x_ref_now, in.ground_z);
        const Eigen::Vector3d term = footstep_term(all, k, leg, x_td, in.x, x_ref_now, in.ground_z);
        EXPECT_GT(term.head<2>().norm(), 1e-3) << heuristic_name(k) << ": the case must exercise the term";
        EXPECT_LT((with - without - Eigen::Vector3d(term.x(), term.y(), 0.0)).norm(), 1e-12)
            << heuristic_name(k) << " leg " << leg << " t_td " << t_td;
        EXPECT_EQ(with.z(), without.z());
      }
      // The state reference does not depend on a footstep heuristic.
      for (double t : {0.0, 0.1, 0.3})
        EXPECT_EQ(reference_state(all, in.x, in.command, in.gait, 0.1, t),
                  reference_state(off, in.x, in.command, in.gait, 0.1, t))
            << heuristic_name(k);
    }
    // A body heuristic off leaves the footstep at a given touchdown state as it was.
    for (Heuristic k : kBody) {
      const RpcBuilderContext off = context(HeuristicSet::all().with(k, false));
      for (int leg = 0; leg < 4; ++leg)
        EXPECT_EQ(heuristic_footstep_W(all, leg, x_td, in.x, x_ref_now, in.ground_z),
                  heuristic_footstep_W(off, leg, x_td, in.x, x_ref_now, in.ground_z))
            << heuristic_name(k);
    }
  }
}

TEST(HeuristicSwitches, EachBodyHeuristicOffRemovesExactlyItsTerm) {
  const RpcBuilderContext all = context();
  const HeuristicParams& hp = all.heuristics;
  const RpcBuildInput in = moving_input(all);
  const Eigen::Vector3d v_H = in.command.v_des_B;
  const double Tp = in.gait->period_s;
  for (double t : {0.0, 0.07, 0.2, 0.3}) {
    const double phi = std::fmod(0.1 + t / Tp, 1.0);
    const StateVec x_all = reference_state(all, in.x, in.command, in.gait, 0.1, t);
    for (Heuristic k : kBody) {
      const StateVec x_off =
          reference_state(context(HeuristicSet::all().with(k, false)), in.x, in.command, in.gait, 0.1, t);
      StateVec term = StateVec::Zero();
      if (k == Heuristic::kOrientationCompensation) term.segment<2>(3) = h::orientation_compensation(hp, v_H);
      if (k == Heuristic::kPeriodicOrientation) term.segment<2>(3) = h::periodic_orientation(hp, phi);
      if (k == Heuristic::kHeightCompensation) term[2] = h::height_compensation(hp, v_H.x());
      EXPECT_GT(term.norm(), 1e-4) << heuristic_name(k) << ": the case must exercise the term";
      EXPECT_LT((x_all - x_off - term).norm(), 1e-12) << heuristic_name(k) << " t " << t;
      // Every other component is bit for bit the same.
      for (int c = 0; c < 12; ++c)
        if (term[c] == 0.0) {
          EXPECT_EQ(x_all[c], x_off[c]) << heuristic_name(k) << " component " << c;
        }
    }
  }
  // The orientation heuristics stay off for a stand, as before (whatever the switches).
  const StateVec stand = reference_state(all, in.x, in.command, find_gait("stand"), 0.0, 0.1);
  EXPECT_EQ(stand[3], 0.0);
  EXPECT_EQ(stand[4], 0.0);
}

TEST(HeuristicSwitches, EachHeuristicOffChangesOnlyWhatItShapesInTheProblem) {
  const RpcBuilderContext all = context();
  const RpcBuildInput in = moving_input(all);
  Segmentation seg;
  const RpcProblem p_all = build_rpc_problem(all, in, &seg);
  for (int j = 0; j < kNumHeuristics; ++j) {
    const Heuristic k = static_cast<Heuristic>(j);
    const RpcProblem p = build_rpc_problem(context(HeuristicSet::all().with(k, false)), in);
    bool feet_moved = false;
    for (int s = 0; s < p.num_segments(); ++s) {
      for (int c = 0; c < 12; ++c) {
        const bool shaped = (k == Heuristic::kHeightCompensation && c == 2) ||
                            ((k == Heuristic::kOrientationCompensation || k == Heuristic::kPeriodicOrientation) &&
                             (c == 3 || c == 4));
        if (!shaped) {
          EXPECT_EQ(p.x_ref[s][c], p_all.x_ref[s][c]) << heuristic_name(k) << " k " << s << " c " << c;
        }
      }
      for (int i = 0; i < p.num_legs; ++i) {
        EXPECT_EQ(p.f_ref_W[s][i], p_all.f_ref_W[s][i]) << heuristic_name(k);
        feet_moved = feet_moved || p.p_foot_ref_W[s][i] != p_all.p_foot_ref_W[s][i];
        if (k == Heuristic::kHeightCompensation) {
          EXPECT_EQ(p.p_foot_ref_W[s][i], p_all.p_foot_ref_W[s][i]);
        }
      }
    }
    // A planted foot keeps where it is through its stance, whatever the switches.
    for (int i = 0; i < p.num_legs; ++i)
      for (int s = 0; p_all.foot_planted[i] && s < p.num_segments() && seg.contact[s][i]; ++s)
        EXPECT_EQ(p.p_foot_ref_W[s][i], in.p_foot_W[i]) << heuristic_name(k) << " leg " << i;
    // The footstep heuristics move the touchdown points; the orientation ones move them through the hip's
    // projection under a pitched or rolled body (4.20 with Theta of the reference); height does not.
    EXPECT_EQ(feet_moved, k != Heuristic::kHeightCompensation) << heuristic_name(k);
  }
}

TEST(HeuristicSwitches, NoneGivesTheThesisBaseCase420) {
  const RpcBuilderContext none = context(HeuristicSet::none());
  const RpcBuilderContext all = context();
  const RpcBuildInput in = moving_input(none);
  Segmentation seg;
  const RpcProblem p = build_rpc_problem(none, in, &seg);
  const RpcProblem p_all = build_rpc_problem(all, in);
  const double phi0 = 0.1, Tp = in.gait->period_s;
  for (int k = 0; k < p.num_segments(); ++k) {
    // Nominal height above the ground, level body; everything else is the command's (as with every heuristic).
    EXPECT_EQ(p.x_ref[k][2], in.ground_z + in.command.height_des) << k;
    EXPECT_EQ(p.x_ref[k][3], 0.0) << k;
    EXPECT_EQ(p.x_ref[k][4], 0.0) << k;
    for (int c : {0, 1, 5, 6, 7, 8, 9, 10, 11}) EXPECT_EQ(p.x_ref[k][c], p_all.x_ref[k][c]) << k << " " << c;
    for (int i = 0; i < p.num_legs; ++i) {
      if (seg.contact[k][i]) continue;
      // A swing foot: under its hip at touchdown, H_r = P^T P (R(Theta) r_hip) (4.20), Theta = (0, 0, psi_td),
      // about the reference CoM at touchdown.
      const double t_td = seg.t_start[k] + Tp * (1.0 - seg.phase[k][i]);
      const StateVec x_td = reference_state(none, in.x, in.command, in.gait, phi0, t_td);
      EXPECT_EQ(x_td[3], 0.0);
      EXPECT_EQ(x_td[4], 0.0);
      const Eigen::Vector3d hip_W = h::rotation_yaw(x_td[5]) * none.physics.hip_B[i];
      const Eigen::Vector3d want(x_td[0] + hip_W.x(), x_td[1] + hip_W.y(), in.ground_z);
      EXPECT_LT((p.p_foot_ref_W[k][i] - want).norm(), 1e-12) << "k " << k << " leg " << i;
    }
  }
  // The fallback's touchdown points (plan executor: the same function) are the hips too, whatever the velocity
  // error, the turn and the body's tilt at touchdown.
  StateVec x_td = reference_state(none, in.x, in.command, in.gait, phi0, 0.2);
  x_td[3] = 0.1;
  x_td[4] = -0.2;
  const StateVec x_ref_now = reference_state(none, in.x, in.command, in.gait, phi0, 0.0);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = h::hip_centred_step(x_td.segment<3>(3), none.physics.hip_B[i]);
    EXPECT_EQ(heuristic_footstep_W(none, i, x_td, in.x, x_ref_now, in.ground_z),
              Eigen::Vector3d(x_td[0] + r.x(), x_td[1] + r.y(), in.ground_z));
  }
}
