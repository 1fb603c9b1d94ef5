// Stage 3 of a balancing tick (lib/src/control/leg_references.h) for one leg of the shipped Mini Cheetah,
// with a tilted, turned, moving body: the stance force in the body frame, the swing Bezier from the foot to
// the footstep (plus the foot radius), the late-contact reach down at seek_speed to seek_depth, the early
// contact held as a stance, and where the next swing starts.
#include <gtest/gtest.h>

#include "control/leg_references.h"
#include "heuristics/heuristics.h"
#include "stage_fixtures.h"

namespace cheetah::control {
namespace {

using testing::ShippedConfig;

constexpr int kLeg = 1;  // FL

struct RefBench {
  ShippedConfig cfg;
  LegReferenceStage stage{cfg.model, cfg.ccfg};
  ContactDecision c;
  LegTarget target;
  LegSchedule ls;
  StateEstimate est;
  Eigen::Vector3d q;

  RefBench() {
    c.num_legs = 4;
    est.rpy = Eigen::Vector3d(0.1, -0.15, 0.7);
    est.R_WB = heuristics::rotation_rpy(est.rpy);
    est.quat_WB = Eigen::Quaterniond(est.R_WB);
    est.p_W = Eigen::Vector3d(0.4, -0.2, 0.28);
    est.v_W = Eigen::Vector3d(0.5, 0.1, -0.05);
    est.omega_B = Eigen::Vector3d(0.2, -0.1, 0.3);
    q = cfg.model.legs[kLeg].q_stand;
    for (int i = 0; i < 4; ++i)
      est.foot_W[i] = est.p_W + est.R_WB * foot_position_body(cfg.model.legs[i], cfg.model.legs[i].q_stand);
    target.f_W = Eigen::Vector3d(3.0, -4.0, 40.0);
    target.footstep_W = Eigen::Vector3d(0.55, -0.02, 0.01);
    target.source = PlanSource::kRpc;
    ls.swing_duration_s = 0.2;
  }
  void set_mode(bool stance, bool late, bool early) {
    c.scheduled[kLeg] = stance || late;
    c.stance[kLeg] = stance;
    c.late[kLeg] = late;
    c.early[kLeg] = early;
  }
  LegReference ref() { return stage.reference(kLeg, c, target, ls, est, q); }
  // A body-frame swing reference back in the world frame.
  Eigen::Vector3d world(const LegReference& r) const { return est.p_W + est.R_WB * r.p_ref_B; }
  Eigen::Vector3d world_velocity(const LegReference& r) const {
    return est.v_W + est.R_WB * (r.v_ref_B + est.omega_B.cross(r.p_ref_B));
  }
  double radius() const { return cfg.model.legs[kLeg].foot_radius; }
};

void expect_vec_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol, const std::string& what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": " << a.transpose() << " vs " << b.transpose();
}

TEST(LegReferences, StanceForceInTheBodyFrame) {
  RefBench b;
  b.set_mode(true, false, false);
  const LegReference r = b.ref();
  EXPECT_EQ(r.mode, LegMode::kStance);
  expect_vec_near(r.f_grf_B, b.est.R_WB.transpose() * b.target.f_W, 1e-12, "f_grf_B = R^T f_W");
  ASSERT_GT((r.f_grf_B - b.target.f_W).norm(), 1.0) << "the pose is not trivial";
  // Damping towards a foot that stays put in the world.
  const Eigen::Vector3d p_foot_B = foot_position_body(b.cfg.model.legs[kLeg], b.q);
  expect_vec_near(r.v_ref_B, -(b.est.R_WB.transpose() * b.est.v_W) - b.est.omega_B.cross(p_foot_B), 1e-12,
                  "v_ref_B");
}

TEST(LegReferences, SwingFromTheFootToTheFootstep) {
  RefBench b;
  b.set_mode(false, false, false);
  const Eigen::Vector3d p0 = b.est.foot_W[kLeg];
  const Eigen::Vector3d pf = b.target.footstep_W + Eigen::Vector3d(0, 0, b.radius());
  b.ls.subphase = 0.0;
  LegReference r = b.ref();
  EXPECT_EQ(r.mode, LegMode::kSwing);
  expect_vec_near(r.p_ref_B, b.est.R_WB.transpose() * (p0 - b.est.p_W), 1e-12, "starts at the foot");
  expect_vec_near(b.world_velocity(r), Eigen::Vector3d::Zero(), 1e-12, "at rest in the world at lift-off");

  // Half way: at the apex, moving horizontally at 1.5 (pf - p0) / T.
  b.est.foot_W[kLeg] += Eigen::Vector3d(0.05, 0.0, 0.04);  // the foot has moved: the trajectory has not
  b.ls.subphase = 0.5;
  r = b.ref();
  EXPECT_NEAR(b.world(r).z(), std::max(p0.z(), pf.z()) + b.cfg.ccfg.swing_height_m, 1e-12);
  const Eigen::Vector3d v = b.world_velocity(r);
  EXPECT_NEAR(v.x(), 1.5 * (pf.x() - p0.x()) / b.ls.swing_duration_s, 1e-9);
  EXPECT_NEAR(v.y(), 1.5 * (pf.y() - p0.y()) / b.ls.swing_duration_s, 1e-9);

  b.ls.subphase = 1.0;
  r = b.ref();
  EXPECT_EQ(r.mode, LegMode::kSwing);
  expect_vec_near(b.world(r), pf, 1e-12, "ends at the footstep plus the foot radius");
  expect_vec_near(r.p_ref_B, b.est.R_WB.transpose() * (pf - b.est.p_W), 1e-12, "in the body frame");
  expect_vec_near(b.world_velocity(r), Eigen::Vector3d::Zero(), 1e-12, "at rest at touchdown");

  // A footstep moved mid-swing moves the end point; the lift-off point stays.
  b.target.footstep_W.x() += 0.03;
  r = b.ref();
  expect_vec_near(b.world(r), pf + Eigen::Vector3d(0.03, 0, 0), 1e-12, "new footstep");
  b.ls.subphase = 0.0;
  r = b.ref();
  expect_vec_near(b.world(r), p0, 1e-12, "lift-off point kept");
}

TEST(LegReferences, NewSwingStartsFromTheFootAfterAStance) {
  RefBench b;
  b.set_mode(false, false, false);
  b.ls.subphase = 0.0;
  const Eigen::Vector3d a = b.est.foot_W[kLeg];
  b.ref();  // swing from a
  b.set_mode(true, false, false);
  b.ref();  // a stance ...
  const Eigen::Vector3d moved = a + Eigen::Vector3d(0.06, -0.02, 0.0);
  b.est.foot_W[kLeg] = moved;
  b.set_mode(false, false, false);
  LegReference r = b.ref();  // ... and the next swing starts where the foot is now
  expect_vec_near(b.world(r), moved, 1e-12, "from the foot's position at lift-off");

  // An early contact in between is not a stance: the swing resumes from its own lift-off point.
  b.est.foot_W[kLeg] = a;
  b.set_mode(false, false, true);
  b.ref();
  b.set_mode(false, false, false);
  r = b.ref();
  expect_vec_near(b.world(r), moved, 1e-12, "early contact keeps the swing");

  // reset() (entering a balancing mode): the next swing starts from the foot again.
  b.stage.reset();
  r = b.ref();
  expect_vec_near(b.world(r), a, 1e-12, "after reset");
}

TEST(LegReferences, LateContactReachesDown) {
  RefBench b;
  b.set_mode(false, true, false);
  const Eigen::Vector3d from = b.est.foot_W[kLeg];
  const double speed = b.cfg.ccfg.seek_speed_mps, depth = b.cfg.ccfg.seek_depth_m;
  ASSERT_GT(speed, 0.0);
  ASSERT_GT(depth, 0.0);
  const double t_full = depth / speed;
  for (double frac : {0.0, 0.25, 0.5, 0.9}) {
    b.est.events[kLeg].event = GaitEvent::kLateContact;
    b.est.events[kLeg].time_in_event_s = frac * t_full;
    // Where the foot is after the first tick is not used: the reach is from where the contact was declared late.
    b.est.foot_W[kLeg] = from + frac * Eigen::Vector3d(0.01, 0.0, -0.5 * depth);
    const LegReference r = b.ref();
    EXPECT_EQ(r.mode, LegMode::kSwing) << frac;
    EXPECT_EQ(r.f_grf_B, Eigen::Vector3d::Zero()) << "no force";
    expect_vec_near(b.world(r), from - Eigen::Vector3d(0, 0, speed * frac * t_full), 1e-12,
                    "below where it was declared late");
    expect_vec_near(b.world_velocity(r), Eigen::Vector3d(0, 0, -speed), 1e-12, "down at seek_speed");
  }
  for (double frac : {1.01, 1.5, 10.0}) {
    b.est.events[kLeg].time_in_event_s = frac * t_full;
    const LegReference r = b.ref();
    expect_vec_near(b.world(r), from - Eigen::Vector3d(0, 0, depth), 1e-12, "stops at seek_depth");
    expect_vec_near(b.world_velocity(r), Eigen::Vector3d::Zero(), 1e-12, "and stays");
  }
  // A new late contact (after a stance) reaches from where the foot is then.
  b.set_mode(true, false, false);
  b.ref();
  const Eigen::Vector3d from2 = from + Eigen::Vector3d(0.05, 0.02, 0.03);
  b.est.foot_W[kLeg] = from2;
  b.est.events[kLeg].time_in_event_s = 0.0;
  b.set_mode(false, true, false);
  const LegReference r = b.ref();
  expect_vec_near(b.world(r), from2, 1e-12, "a new seek starts at the foot");
  // And the swing after a late contact starts from the foot too.
  const Eigen::Vector3d from3 = from2 - Eigen::Vector3d(0, 0, 0.02);
  b.est.foot_W[kLeg] = from3;
  b.set_mode(false, false, false);
  b.ls.subphase = 0.0;
  expect_vec_near(b.world(b.ref()), from3, 1e-12, "swing after the reach");
}

TEST(LegReferences, EarlyContactHeldAsStance) {
  RefBench b;
  b.set_mode(false, false, true);
  b.ls.subphase = 0.7;
  b.target.f_W = Eigen::Vector3d(0.5, 0.2, 12.0);  // whatever the filter gave the leg
  const LegReference r = b.ref();
  EXPECT_EQ(r.mode, LegMode::kStance);
  expect_vec_near(r.f_grf_B, b.est.R_WB.transpose() * b.target.f_W, 1e-12, "the target's force");
}

}  // namespace
}  // namespace cheetah::control

namespace cheetah::control {
namespace {
TEST(LegReferences, ASwingFootstepStaysOutboardOfTheFootAcrossTheBody) {
  RefBench b;
  b.set_mode(false, false, false);
  const double gap = b.cfg.ccfg.min_foot_gap_m;
  ASSERT_GT(gap, 0.0);
  const Eigen::Vector3d lat_W = Eigen::Vector3d(b.est.R_WB(0, 1), b.est.R_WB(1, 1), 0).normalized();  // left
  const Eigen::Vector3d fr = b.est.foot_W[0];  // FR, the partner of FL
  const Eigen::Vector3d fwd_W = Eigen::Vector3d(-lat_W.y(), lat_W.x(), 0);
  b.ls.subphase = 1.0;
  // A footstep to the right of the FR foot (the legs would cross): moved left, along the lateral axis only.
  b.target.footstep_W = fr + 0.05 * fwd_W - 0.03 * lat_W;
  b.target.footstep_W.z() = 0.0;
  LegReference r = b.ref();
  const Eigen::Vector3d end = b.world(r) - Eigen::Vector3d(0, 0, b.radius());
  EXPECT_NEAR((end - fr).dot(lat_W), gap, 1e-9);
  EXPECT_NEAR((end - b.target.footstep_W).dot(fwd_W), 0.0, 1e-9);
  // Already far enough outboard: untouched.
  b.target.footstep_W = fr + 0.05 * fwd_W + (gap + 0.02) * lat_W;
  r = b.ref();
  expect_vec_near(b.world(r), b.target.footstep_W + Eigen::Vector3d(0, 0, b.radius()), 1e-12, "outboard");
}
}  // namespace
}  // namespace cheetah::control
