// Terrain and contact materials: the analytic terrain height agrees with the geometry ODE collides with, the
// robot rests on it, and per-patch friction, stiffness and restitution and the shaking platform act as set.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.h"

using namespace cheetah;
using namespace cheetah::sim;
using cheetah::sim::testing::hold_stance;
using cheetah::sim::testing::mini_cheetah;
using cheetah::sim::testing::rest_trunk_on_slope;

namespace {
const double kZero[12] = {0};
constexpr double kG = 9.81;

SimOptions trunk_only() {
  SimOptions o;
  o.with_legs = false;
  return o;
}

// Lowest point of each foot sphere above the surface under its centre, after holding the stance.
std::array<double, 4> foot_gaps_after_standing(Simulator& sim, int steps) {
  hold_stance(sim, steps);
  EXPECT_TRUE(sim.ok()) << sim.last_error();
  std::array<double, 4> gap{};
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector3d p = sim.truth().p_foot_W[l];
    gap[l] = p.z() - sim.model().legs[l].foot_radius - sim.surface_height(p.x(), p.y());
  }
  return gap;
}
}  // namespace

TEST(SimTerrain, AnalyticHeightMatchesTheCollisionGeometry) {
  // Flat, slope, yawed blocks and stairs: terrain_height() is what a ray cast on ODE's geoms finds.
  Scenario slope_sc;
  slope_sc.terrain = TerrainType::kSlope;
  slope_sc.slope_angle_rad = 12.0 * M_PI / 180;
  const Scenario& slope = slope_sc;
  const Scenario blocks = load_scenario("config/scenarios/blocks.yaml");
  const Scenario stairs = load_scenario("config/scenarios/stairs.yaml");
  for (const Scenario* sc : {&slope, &blocks, &stairs}) {
    Simulator sim(mini_cheetah(), *sc, 1, trunk_only());
    int raised = 0;
    for (double x = -0.5; x <= 3.0; x += 0.0137)
      for (double y = -0.4; y <= 0.4; y += 0.0291) {
        const double h = sim.terrain_height(x, y);
        ASSERT_NEAR(sim.surface_height(x, y), h, 1e-9) << sc->name << " at " << x << ", " << y;
        if (h > 1e-6) ++raised;
      }
    EXPECT_GT(raised, 100) << sc->name;
  }
}

TEST(SimTerrain, RoughHeightFieldIsSeededBoundedAndUnderTheAnalyticBound) {
  Scenario sc = load_scenario("config/scenarios/rough.yaml");
  const double amp = sc.rough.amplitude_m;
  Simulator a(mini_cheetah(), sc, 1, trunk_only()), b(mini_cheetah(), sc, 2, trunk_only());
  sc.rough.seed += 1;
  Simulator c(mini_cheetah(), sc, 1, trunk_only());
  double lo = 1, hi = -1;
  int differ = 0, n = 0;
  for (double x = -1.5; x <= 1.5; x += 0.031)
    for (double y = -1.5; y <= 1.5; y += 0.037) {
      const double h = a.surface_height(x, y);
      // The physics seed does not change the terrain; the terrain's own seed does.
      ASSERT_EQ(h, b.surface_height(x, y));
      if (std::abs(h - c.surface_height(x, y)) > 1e-4) ++differ;
      // The placement bound (the cell's highest sample) is never below the real surface.
      ASSERT_LE(h, a.terrain_height(x, y) + 1e-9) << x << ", " << y;
      lo = std::min(lo, h);
      hi = std::max(hi, h);
      ++n;
    }
  EXPECT_GE(lo, -1e-9);
  EXPECT_LE(hi, amp + 1e-9);
  EXPECT_GT(hi - lo, 0.8 * amp);  // it is rough
  EXPECT_GT(differ, n / 2);
}

TEST(SimTerrain, RobotStandsOnRoughGroundWithEachFootOnTheSurface) {
  Scenario sc = load_scenario("config/scenarios/rough.yaml");
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.37, -0.21)}) {
    sc.initial.position_xy_W = xy;
    Simulator sim(mini_cheetah(), sc, 1);
    const std::array<double, 4> gap = foot_gaps_after_standing(sim, 600);
    for (int l = 0; l < 4; ++l) {
      EXPECT_TRUE(sim.truth().contact[l]) << "leg " << l;
      // A sphere on a tilted triangle touches off its centre line: a gap of a few mm at most.
      EXPECT_GT(gap[l], -0.005) << "leg " << l;
      EXPECT_LT(gap[l], 0.005) << "leg " << l;
    }
    EXPECT_LT(sim.truth().max_penetration_m, 0.005);
  }
}

TEST(SimTerrain, RobotStandsOnAYawedBlockAtItsTop) {
  Scenario sc;
  sc.terrain = TerrainType::kBlocks;
  sc.blocks.push_back({Eigen::Vector3d(0.0, 0.0, 0.04), Eigen::Vector3d(0.8, 0.6, 0.08), 20.0 * M_PI / 180});
  Simulator sim(mini_cheetah(), sc, 1);
  hold_stance(sim, 1500);
  ASSERT_TRUE(sim.ok()) << sim.last_error();
  EXPECT_NEAR(sim.truth().p_W.z(), 0.08 + mini_cheetah().nominal_body_height, 0.01);
  for (int l = 0; l < 4; ++l) {
    EXPECT_TRUE(sim.truth().contact[l]);
    EXPECT_NEAR(sim.truth().p_foot_W[l].z(), 0.08 + mini_cheetah().legs[l].foot_radius, 0.003);
  }
}

namespace {
// Down-slope displacement of the trunk box resting `along_m` up a slope after `seconds`.
double slide_at(const Scenario& sc, double along_m, double seconds) {
  Simulator sim(mini_cheetah(), sc, 1, trunk_only());
  const Eigen::Vector3d down = rest_trunk_on_slope(sim, sc.slope_angle_rad, along_m);
  const Eigen::Vector3d p0 = sim.truth().p_W;
  for (int k = 0; k < static_cast<int>(seconds / sim.dt_s()); ++k) EXPECT_EQ(sim.step(kZero), StepStatus::kOk);
  return (sim.truth().p_W - p0).dot(down);
}
}  // namespace

TEST(SimTerrain, SlipperyPatchSlidesWhereTheGroundHolds) {
  Scenario sc;
  sc.terrain = TerrainType::kSlope;
  sc.slope_angle_rad = 15.0 * M_PI / 180;  // tan = 0.268
  sc.ground.mu = 0.6;
  MaterialPatch ice;
  ice.x_min_m = 1.0;
  ice.x_max_m = 4.0;
  ice.y_min_m = -1.0;
  ice.y_max_m = 1.0;
  ice.material = sc.ground;
  ice.material.mu = 0.1;
  sc.patches.push_back(ice);
  const double on_ice = slide_at(sc, 3.0, 0.5), on_ground = slide_at(sc, -1.0, 0.5);
  // a = g (sin - mu cos) = 1.59 m/s^2 on the patch: 0.2 m in 0.5 s.
  const double a = sc.slope_angle_rad, expected = 0.5 * kG * (std::sin(a) - 0.1 * std::cos(a)) * 0.25;
  EXPECT_NEAR(on_ice, expected, 0.05 * expected);
  EXPECT_LT(std::abs(on_ground), 1e-3);
}

TEST(SimTerrain, CompliantPatchSinksByItsStiffnessAndBounces) {
  const Scenario sc = load_scenario("config/scenarios/compliant.yaml");
  ASSERT_EQ(sc.patches.size(), 2u);
  const double m = mini_cheetah().trunk.mass, half = mini_cheetah().trunk_size.z() / 2;
  // Resting: four corner contacts of stiffness k each sink m g / (4 k) (soft patch vs the stiff ground).
  for (double x : {0.0, -1.5}) {
    Scenario s = sc;
    s.initial.position_xy_W = {x, 0.0};
    Simulator sim(mini_cheetah(), s, 1, trunk_only());
    for (int i = 0; i < 2000; ++i) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    const double k = x == 0.0 ? sc.patches[0].material.stiffness_N_per_m : sc.ground.stiffness_N_per_m;
    const double expected = m * kG / (4 * k);
    EXPECT_NEAR(half - sim.truth().p_W.z(), expected, 0.05 * expected + 2e-6) << "x " << x;
  }
  // Dropped on the bouncy patch (restitution 0.5) it comes back up; on the ground (0) it does not.
  for (double x : {1.0, -1.5}) {
    Scenario s = sc;
    s.initial.position_xy_W = {x, 0.0};
    s.initial.drop_height_m = 0.2;
    Simulator sim(mini_cheetah(), s, 1, trunk_only());
    double v_impact = 0, v_up = 0;
    for (int i = 0; i < 400; ++i) {
      ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
      v_impact = std::min(v_impact, sim.truth().v_W.z());
      v_up = std::max(v_up, sim.truth().v_W.z());
    }
    const double e = x == 1.0 ? sc.patches[1].material.restitution : 0.0;
    EXPECT_NEAR(v_impact, -std::sqrt(2 * kG * 0.2), 0.05);
    EXPECT_NEAR(v_up, -e * v_impact, 0.15 * std::abs(v_impact)) << "x " << x;
  }
}

TEST(SimTerrain, ShakingPlatformCarriesWhatRestsOnIt) {
  Scenario sc = load_scenario("config/scenarios/shaking.yaml");
  const ShakingPlatform& p = sc.platform;
  ASSERT_TRUE(p.enabled);
  // Peak platform acceleration A (2 pi f)^2 stays below mu g horizontally and below g vertically: the box sticks.
  const double om = 2 * M_PI * p.frequency_hz;
  ASSERT_LT(p.amplitude_m.head<2>().norm() * om * om, sc.ground.mu * kG);
  Simulator sim(mini_cheetah(), sc, 1, trunk_only());
  const Eigen::Vector3d p0 = sim.truth().p_W;
  // The platform starts moving at full speed A 2 pi f: the box slips at first, then sticks.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double worst = 0, moved = 0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    const Eigen::Vector3d platform = p.amplitude_m * std::sin(om * sim.time_s());
    const Eigen::Vector3d d = sim.truth().p_W - p0;
    if (k == 200) offset = d - platform;
    if (k > 200) worst = std::max(worst, (d - platform - offset).norm());
    moved = std::max(moved, d.head<2>().norm());
    // The collision surface moves with the platform.
    if (k % 100 == 0) {
      ASSERT_NEAR(sim.surface_height(0.1, 0.1), p.top_z_m + platform.z(), 2e-4);
    }
  }
  EXPECT_GT(moved, 0.9 * p.amplitude_m.head<2>().norm());
  EXPECT_LT(offset.norm(), 0.01);
  EXPECT_LT(worst, 5e-4);
}

TEST(SimTerrain, DefaultGroundFrictionIsSixTenths) {
  EXPECT_DOUBLE_EQ(Scenario{}.ground.mu, 0.6);
  EXPECT_DOUBLE_EQ(load_scenario("config/scenarios/flat.yaml").ground.mu, 0.6);
}
