// Scenario files: every shipped file loads and builds a world; bad files name the key.
#include <gtest/gtest.h>

#include <glob.h>

#include "sim_test_util.h"

using namespace cheetah::sim;
using cheetah::sim::testing::mini_cheetah;

namespace {
std::vector<std::string> scenario_files() {
  glob_t g;
  std::vector<std::string> out;
  if (glob("config/scenarios/*.yaml", 0, nullptr, &g) == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) out.push_back(g.gl_pathv[i]);
  globfree(&g);
  return out;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "test.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, EveryShippedFileLoadsAndSteps) {
  const auto files = scenario_files();
  ASSERT_GE(files.size(), 8u);
  const double zero[12] = {0};
  for (const auto& f : files) {
    const Scenario s = load_scenario(f);
    Simulator sim(mini_cheetah(), s, 1);
    for (int k = 0; k < 50; ++k) ASSERT_EQ(sim.step(zero), StepStatus::kOk) << f << ": " << sim.last_error();
  }
}

TEST(Scenario, ParsesTerrainPatchesAndDisturbances) {
  const Scenario s = load_scenario("config/scenarios/push_recovery.yaml");
  ASSERT_EQ(s.disturbances.size(), 3u);
  EXPECT_EQ(s.disturbances[0].type, DisturbanceType::kTrunkImpulse);
  EXPECT_DOUBLE_EQ(s.disturbances[0].vector_W.y(), 4.0);
  EXPECT_EQ(s.disturbances[2].leg, 0);
  EXPECT_EQ(s.disturbances[2].link, LegLink::kShank);
  const Scenario sl = load_scenario("config/scenarios/slippery.yaml");
  ASSERT_EQ(sl.patches.size(), 2u);
  EXPECT_DOUBLE_EQ(sl.patches[1].material.mu, 0.05);
  EXPECT_DOUBLE_EQ(sl.patches[1].material.stiffness_N_per_m, sl.ground.stiffness_N_per_m);
  const Scenario st = load_scenario("config/scenarios/stairs.yaml");
  EXPECT_EQ(st.terrain, TerrainType::kStairs);
  EXPECT_EQ(st.stairs.num_steps, 5);
}

TEST(Scenario, StairsTerrainHeightAndStartPose) {
  const Scenario s = load_scenario("config/scenarios/stairs.yaml");
  Simulator sim(mini_cheetah(), s, 1);
  EXPECT_DOUBLE_EQ(sim.terrain_height(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(sim.terrain_height(0.6, 0.0), 0.05);
  EXPECT_DOUBLE_EQ(sim.terrain_height(0.9, 0.0), 0.10);
}

TEST(Scenario, ErrorsNameTheKey) {
  EXPECT_NE(error_of("terrain: {type: flat, slop_deg: 3}").find("'terrain.slop_deg'"), std::string::npos);
  EXPECT_NE(error_of("terrain: {type: volcano}").find("'terrain.type'"), std::string::npos);
  EXPECT_NE(error_of("ground: {mu: -1}").find("'ground.mu'"), std::string::npos);
  EXPECT_NE(error_of("ground: {mu: abc}").find("'ground.mu'"), std::string::npos);
  EXPECT_NE(error_of("terrain: {type: slope}").find("'terrain.slope_deg'"), std::string::npos);
  EXPECT_NE(error_of("disturbances: [{time_s: 1, type: impulse}]").find("'disturbances[0].impulse_W'"),
            std::string::npos);
  EXPECT_NE(error_of("disturbances: [{time_s: 1, type: leg_impulse, leg: XX, impulse_W: [1,0,0]}]")
                .find("'disturbances[0].leg'"),
            std::string::npos);
  EXPECT_NE(error_of("patches: [{x_m: [1, 0], y_m: [0, 1], mu: 0.1}]").find("'patches[0].x_m'"),
            std::string::npos);
  EXPECT_NE(error_of("initial: {v_W: [1, 2]}").find("'initial.v_W'"), std::string::npos);
  EXPECT_NE(error_of("{{{").find("not valid YAML"), std::string::npos);
  try {
    load_scenario("config/scenarios/does_not_exist.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}
