#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "heuristics/heuristics.h"
#include "rpc/problem_builder.h"

using namespace cheetah;
using namespace cheetah::rpc;

namespace {

RpcBuilderContext context() {
  return make_builder_context(load_robot_model("config/robots/mini_cheetah.yaml"), load_rpc_config("config/rpc/rpc.yaml"),
                              load_heuristic_params("config/heuristics/mini_cheetah.yaml"));
}

RpcBuildInput standing_input(const RpcBuilderContext& ctx, const std::string& gait, double phi0) {
  RpcBuildInput in;
  in.gait = find_gait(gait);
  in.leg_phase = leg_phases(*in.gait, phi0);
  in.x.setZero();
  in.x[2] = 0.29;
  for (const auto& hip : ctx.physics.hip_B) in.p_foot_W.push_back(Eigen::Vector3d(hip.x(), hip.y(), 0.0));
  in.command.height_des = 0.29;
  return in;
}

}  // namespace

TEST(ProblemBuilder, ShapesAndPhysicsFromTheFiles) {
  const RpcBuilderContext ctx = context();
  const RpcProblem p = build_rpc_problem(ctx, standing_input(ctx, "trot", 0.1));
  const int N = ctx.config.num_segments;
  ASSERT_EQ(p.num_segments(), N);
  EXPECT_EQ(p.num_legs, 4);
  EXPECT_EQ(p.x_ref.size(), static_cast<size_t>(N));
  EXPECT_EQ(p.p_foot_ref_W.size(), static_cast<size_t>(N));
  EXPECT_EQ(p.f_ref_W[0].size(), 4u);
  EXPECT_DOUBLE_EQ(p.physics.mass, 9.0);
  EXPECT_DOUBLE_EQ(p.physics.inertia_B(1, 1), 0.26);
  // The footstep centre is where a vertical leg stands: abad joint 0.049 + abad link 0.062 + shank offset 0.004.
  EXPECT_DOUBLE_EQ(p.physics.hip_B[1].y(), 0.049 + 0.062 + 0.004);
  EXPECT_DOUBLE_EQ(p.physics.hip_B[0].y(), -(0.049 + 0.062 + 0.004));
  EXPECT_DOUBLE_EQ(p.physics.hip_B[0].x(), 0.19);
  EXPECT_DOUBLE_EQ(p.physics.mu, ctx.config.mu);
  EXPECT_DOUBLE_EQ(p.weights.Q[2], ctx.config.weights.Q[2]);
  EXPECT_EQ(p.foot_planted, (std::vector<uint8_t>{1, 0, 0, 1}));
}

TEST(ProblemBuilder, TrotForwardCarriesFootstepsInTheWorldFrame) {
  RpcBuilderContext ctx = context();
  // Level body reference, so that the hip-centred term is exactly the hip (pitch would move it by 1 - cos).
  ctx.heuristics.orient_a1.setZero();
  ctx.heuristics.periodic_b.setZero();
  RpcBuildInput in = standing_input(ctx, "trot", 0.1);
  in.x[6] = 1.0;
  in.command.v_des_B = Eigen::Vector3d(1.0, 0, 0);
  Segmentation seg;
  const RpcProblem p = build_rpc_problem(ctx, in, &seg);
  // Planted feet (FR, BL) keep their current position through their whole stance.
  for (int leg : {0, 3})
    for (int k = 0; k < p.num_segments() && seg.contact[k][leg]; ++k)
      EXPECT_LT((p.p_foot_ref_W[k][leg] - in.p_foot_W[leg]).norm(), 1e-12) << "leg " << leg << " k " << k;
  // The swing feet (FL, BR) touch down at 0.2 s, ahead of their hip by a1 * v (translational stepping),
  // and keep that point through the stance that follows.
  const int k_td = 4;
  ASSERT_TRUE(seg.contact[k_td][1] && !seg.contact[k_td - 1][1]);
  const double x_com_td = 1.0 * seg.t_start[k_td];
  for (int leg : {1, 2}) {
    const Eigen::Vector3d want(x_com_td + ctx.physics.hip_B[leg].x() + 0.125 * 1.0, ctx.physics.hip_B[leg].y(), 0.0);
    EXPECT_LT((p.p_foot_ref_W[k_td][leg] - want).norm(), 1e-9) << leg << ": " << p.p_foot_ref_W[k_td][leg].transpose();
    for (int k = k_td; k < p.num_segments() && seg.contact[k][leg]; ++k)
      EXPECT_LT((p.p_foot_ref_W[k][leg] - p.p_foot_ref_W[k_td][leg]).norm(), 1e-12);
    // During swing the reference is already the touchdown point.
    EXPECT_LT((p.p_foot_ref_W[0][leg] - p.p_foot_ref_W[k_td][leg]).norm(), 1e-9);
  }
  // The state reference moves on at the commanded speed.
  for (int k = 0; k < p.num_segments(); ++k) {
    const double t = seg.t_start[k] + seg.dt[k];
    EXPECT_NEAR(p.x_ref[k][0], t, 1e-12);
    EXPECT_NEAR(p.x_ref[k][6], 1.0, 1e-12);
  }
}

TEST(ProblemBuilder, ForcesCarryTheWeightAndVanishInSwingAndFlight) {
  const RpcBuilderContext ctx = context();
  for (const std::string gait : {"trot", "pronk", "bound", "amble", "stand"}) {
    const RpcBuildInput in = standing_input(ctx, gait, 0.02);
    Segmentation seg;
    const RpcProblem p = build_rpc_problem(ctx, in, &seg);
    const double xi = heuristics::gait_impulse_factor(*in.gait);
    for (int k = 0; k < p.num_segments(); ++k) {
      Eigen::Vector3d total = Eigen::Vector3d::Zero();
      for (int i = 0; i < 4; ++i) {
        if (!p.contact[k][i]) {
          EXPECT_EQ(p.f_ref_W[k][i].norm(), 0.0) << gait;
        }
        total += p.f_ref_W[k][i];
      }
      const double want = seg.flight[k] ? 0.0 : 9.0 * 9.81 * xi;
      EXPECT_NEAR(total.z(), want, 1e-9) << gait << " k " << k;
    }
  }
}

// The orientation fits (4.11)-(4.13) come from stepping gaits: a trot at rest keeps the fitted offset, a stand
// is level (Cheetah 3's pitch fit is -0.0475 rad at zero speed).
TEST(ProblemBuilder, StandingReferenceIsLevel) {
  RpcBuilderContext ctx = context();
  ctx.heuristics.orient_a0 = Eigen::Vector2d(0.01, -0.0475);
  ctx.heuristics.periodic_b.setZero();
  for (const char* gait : {"stand", "trot"}) {
    const RpcBuildInput in = standing_input(ctx, gait, 0.0);
    const StateVec xr = reference_state(ctx, in.x, in.command, in.gait, 0.0, 0.2);
    const bool stand = std::string(gait) == "stand";
    EXPECT_NEAR(xr[3], stand ? 0.0 : 0.01, 1e-12) << gait;
    EXPECT_NEAR(xr[4], stand ? 0.0 : -0.0475, 1e-12) << gait;
  }
}

TEST(ProblemBuilder, TurningReferenceFollowsTheArc) {
  const RpcBuilderContext ctx = context();
  RpcBuildInput in = standing_input(ctx, "trot", 0.0);
  in.x[5] = 0.4;
  in.command.v_des_B = Eigen::Vector3d(1.0, 0.3, 0);
  in.command.yaw_rate_des = 2.0;
  const double t = 0.37;
  const StateVec xr = reference_state(ctx, in.x, in.command, in.gait, 0.0, t);
  // Integrate the rotating velocity numerically.
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  const int n = 100000;
  for (int j = 0; j < n; ++j) {
    const double s = (j + 0.5) * t / n;
    p += (heuristics::rotation_yaw(0.4 + 2.0 * s) * Eigen::Vector3d(1.0, 0.3, 0)).head<2>() * (t / n);
  }
  EXPECT_LT((xr.head<2>() - p).norm(), 1e-8);
  EXPECT_NEAR(xr[5], 0.4 + 2.0 * t, 1e-12);
  EXPECT_NEAR(xr[11], 2.0, 1e-12);
  // The centripetal term of the force reference points to the centre of the turn (left of the velocity).
  const Eigen::Vector3d f = heuristic_force_W(ctx, xr, 1.0, 2);
  const Eigen::Vector3d v = xr.segment<3>(6);
  EXPECT_GT(Eigen::Vector3d::UnitZ().cross(v).dot(f), 0.0);
}

TEST(ProblemBuilder, CapturePointStepsTowardsAPush) {
  const RpcBuilderContext ctx = context();
  RpcBuildInput in = standing_input(ctx, "trot", 0.1);
  const RpcProblem still = build_rpc_problem(ctx, in);
  in.x[7] = 1.5;  // pushed sideways at 1.5 m/s, command zero
  const RpcProblem pushed = build_rpc_problem(ctx, in);
  const double shift = std::sqrt(0.29 / 9.81) * 1.5;
  // Swing feet land further left by the capture-point distance; planted feet stay where they are.
  EXPECT_NEAR(pushed.p_foot_ref_W[0][1].y() - still.p_foot_ref_W[0][1].y(), shift, 1e-9);
  EXPECT_NEAR(pushed.p_foot_ref_W[0][0].y() - still.p_foot_ref_W[0][0].y(), 0.0, 1e-12);
}

TEST(ProblemBuilder, HeuristicGuessMatchesTheReferences) {
  const RpcBuilderContext ctx = context();
  const RpcProblem p = build_rpc_problem(ctx, standing_input(ctx, "trot", 0.3));
  RpcSolution g;
  heuristic_guess(p, &g);
  ASSERT_EQ(g.x.size(), p.dt.size() + 1);
  EXPECT_EQ((g.x[0] - p.x0).norm(), 0.0);
  for (int k = 0; k < p.num_segments(); ++k)
    for (int i = 0; i < 4; ++i)
      EXPECT_LT((g.x[k].head<3>() + g.r_W[k][i] - p.p_foot_ref_W[k][i]).norm(), 1e-12);
}

// Late contact (Fig. 2-9): a stance foot that has not found the ground carries no force in the first segment;
// the schedule's later stance segments are kept, and the plan still solves with the other feet.
TEST(ProblemBuilder, LateFootCarriesNoForceInTheFirstSegment) {
  const RpcBuilderContext ctx = context();
  for (const std::string gait : {"trot", "stand"}) {
    RpcBuildInput in = standing_input(ctx, gait, 0.02);
    Segmentation plain_seg, seg;
    const RpcProblem plain = build_rpc_problem(ctx, in, &plain_seg);
    int late = -1;
    for (int i = 0; i < 4 && late < 0; ++i)
      if (plain.contact[0][i]) late = i;
    ASSERT_GE(late, 0) << gait;
    in.foot_late.assign(4, 0);
    in.foot_late[late] = 1;
    const RpcProblem p = build_rpc_problem(ctx, in, &seg);
    EXPECT_EQ(p.contact[0][late], 0) << gait;
    EXPECT_EQ(p.f_ref_W[0][late].norm(), 0.0) << gait;
    EXPECT_EQ(p.foot_planted[late], 0) << gait;
    for (int i = 0; i < 4; ++i) {
      if (i != late) {
        EXPECT_EQ(p.contact[0][i], plain.contact[0][i]) << gait;
      }
    }
    for (int k = 1; k < p.num_segments(); ++k) EXPECT_EQ(p.contact[k], plain.contact[k]) << gait << " k " << k;
    EXPECT_EQ(seg.mode_switch[1], seg.contact[1] != seg.contact[0] ? 1 : 0) << gait;
    // The weight is shared by the feet left in segment 0.
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) total += p.f_ref_W[0][i];
    EXPECT_NEAR(total.z(), 9.0 * 9.81 * heuristics::gait_impulse_factor(*in.gait), 1e-9) << gait;
  }
  RpcBuildInput in = standing_input(ctx, "trot", 0.1);
  in.foot_late.assign(3, 0);
  EXPECT_THROW(build_rpc_problem(ctx, in), std::invalid_argument);
}

// Position hold: at a zero command the reference keeps the CoM over the anchor; a moving command ignores it.
TEST(ProblemBuilder, PositionHoldKeepsTheReferenceOverTheAnchor) {
  const RpcBuilderContext ctx = context();
  for (const std::string gait : {"trot", "stand"}) {
    RpcBuildInput in = standing_input(ctx, gait, 0.02);
    in.x[0] = 0.05;  // the body has moved 5 cm forward and 3 cm left of the anchor
    in.x[1] = 0.03;
    in.command.hold_position = true;
    in.command.p_hold_W = Eigen::Vector2d(0.0, 0.0);
    const RpcProblem p = build_rpc_problem(ctx, in);
    for (int k = 0; k < p.num_segments(); ++k) EXPECT_LT(p.x_ref[k].head<2>().norm(), 1e-12) << gait << " k " << k;
    in.command.hold_position = false;
    const RpcProblem free = build_rpc_problem(ctx, in);
    EXPECT_NEAR(free.x_ref[0][0], 0.05, 1e-12) << gait;
    in.command.hold_position = true;
    in.command.v_des_B = Eigen::Vector3d(0.5, 0.0, 0.0);  // a moving command: the hold does not apply
    const RpcProblem moving = build_rpc_problem(ctx, in);
    EXPECT_GT(moving.x_ref[0][0], 0.05) << gait;
    in.command.v_des_B.setZero();
    in.command.p_hold_W.x() = NAN;
    EXPECT_THROW(build_rpc_problem(ctx, in), std::invalid_argument);
  }
}

TEST(ProblemBuilder, RefusesBadInput) {
  const RpcBuilderContext ctx = context();
  RpcBuildInput in = standing_input(ctx, "trot", 0.1);
  in.x[4] = NAN;
  EXPECT_THROW(build_rpc_problem(ctx, in), std::invalid_argument);
  in = standing_input(ctx, "trot", 0.1);
  in.p_foot_W.pop_back();
  EXPECT_THROW(build_rpc_problem(ctx, in), std::invalid_argument);
  in = standing_input(ctx, "trot", 0.1);
  in.command.height_des = -0.1;
  EXPECT_THROW(build_rpc_problem(ctx, in), std::invalid_argument);
  in = standing_input(ctx, "trot", 0.1);
  in.gait = nullptr;
  EXPECT_THROW(build_rpc_problem(ctx, in), std::invalid_argument);
}

TEST(RpcConfig, ErrorsNameTheKey) {
  EXPECT_NO_THROW(load_rpc_config("config/rpc/rpc.yaml"));
  try {
    parse_rpc_config("horizon: {dt_nominal: 0.05}\n", "x.yaml");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("horizon.num_segments"), std::string::npos) << e.what();
  }
  // The recovery period: 0 (the gait's own) or at least 0.1 s.
  std::ifstream f("config/rpc/rpc.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const std::string key = "recovery_period: ";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  const size_t end = text.find_first_of(" \n", at + key.size());
  const double in_file = std::stod(text.substr(at + key.size(), end - at - key.size()));
  EXPECT_NEAR(parse_rpc_config(text, "rpc.yaml").recovery_period_s, in_file, 1e-12);
  for (const char* bad : {"0.05", "-1", "nan"}) {
    const std::string t = text.substr(0, at + key.size()) + bad + text.substr(end);
    try {
      parse_rpc_config(t, "rpc.yaml");
      FAIL() << bad;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("gait_switch.recovery_period"), std::string::npos) << e.what();
    }
  }
  // The KKT solver: ldl or mumps, nothing else.
  const std::string ls_key = "linear_solver: ldl";
  const size_t ls_at = text.find(ls_key);
  ASSERT_NE(ls_at, std::string::npos);
  EXPECT_EQ(parse_rpc_config(text, "rpc.yaml").linear_solver, "ldl");
  const auto with_solver = [&](const std::string& v) {
    return text.substr(0, ls_at) + "linear_solver: " + v + text.substr(ls_at + ls_key.size());
  };
  EXPECT_EQ(parse_rpc_config(with_solver("mumps"), "rpc.yaml").linear_solver, "mumps");
  for (const char* bad : {"ma97", "[ldl]", "''"}) {
    try {
      parse_rpc_config(with_solver(bad), "rpc.yaml");
      FAIL() << bad;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("solver.linear_solver"), std::string::npos) << e.what();
    }
  }
}

namespace cheetah::rpc {
namespace {

// The cost's reference velocity goes from the current one to the command (exp(-t / tau)); the position
// integrates it; only the error beyond the deadband is blended; tau = 0 leaves the reference alone.
TEST(VelocityBlendedReference, FromCurrentToCommand) {
  StateVec x_ref = StateVec::Zero(), x0 = StateVec::Zero();
  x_ref[6] = 0.5;           // command 0.5 m/s forward
  x0[6] = 1.5;              // pushed to 1.5 m/s
  x0[7] = 0.1;              // a small lateral error, inside the deadband below
  const Eigen::Vector3d v_cmd(0.5, 0.0, 0.0);
  EXPECT_TRUE(velocity_blended_reference(x_ref, x0, v_cmd, 0.3, 0.0).isApprox(x_ref));
  const double tau = 0.15;
  StateVec x = velocity_blended_reference(x_ref, x0, v_cmd, 1e-6, tau);
  EXPECT_NEAR(x[6], 1.5, 1e-4);
  x = velocity_blended_reference(x_ref, x0, v_cmd, 0.15, tau);
  EXPECT_NEAR(x[6], 0.5 + 1.0 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(x[0], 1.0 * tau * (1.0 - std::exp(-1.0)), 1e-12);
  x = velocity_blended_reference(x_ref, x0, v_cmd, 5.0, tau);
  EXPECT_NEAR(x[6], 0.5, 1e-9);
  EXPECT_NEAR(x[0], tau, 1e-9);   // the extra distance of the decay, then the command's own
  x = velocity_blended_reference(x_ref, x0, v_cmd, 0.15, tau, 0.2);
  EXPECT_NEAR(x[6], 0.5 + 0.8 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(x[7], 0.0, 1e-12);  // 0.1 m/s is inside the deadband
  EXPECT_DOUBLE_EQ(x[8], x_ref[8]);  // vertical velocity is never blended
}

}  // namespace
}  // namespace cheetah::rpc
