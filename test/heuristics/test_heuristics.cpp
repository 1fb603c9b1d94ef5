#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "gait/gait_table.h"
#include "heuristics/heuristic_params.h"
#include "heuristics/heuristics.h"
#include "model/robot_model.h"

using namespace cheetah;
namespace h = cheetah::heuristics;

namespace {
const Eigen::Vector3d kHipFL(0.19, 0.049, 0.0);
void expect_vec(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << " want " << b.transpose();
}
}  // namespace

TEST(HipCentredStepping, LevelBodyGivesTheHipOnTheGround) {
  expect_vec(h::hip_centred_step(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.19, 0.049, -0.05)),
             Eigen::Vector3d(0.19, 0.049, 0.0));
}

TEST(HipCentredStepping, YawRotatesThePoint) {
  // Yaw 90 deg: the front-left hip (x fwd, y left) points along +y and -x in the world.
  expect_vec(h::hip_centred_step(Eigen::Vector3d(0, 0, M_PI / 2), kHipFL), Eigen::Vector3d(-0.049, 0.19, 0.0));
}

TEST(HipCentredStepping, PitchMovesTheFrontHipBackOnTheGround) {
  // Pitch 0.3 rad (nose down, about +y): x' = x cos(0.3) + z sin(0.3), z discarded.
  const Eigen::Vector3d hip(0.19, 0.0, 0.0);
  expect_vec(h::hip_centred_step(Eigen::Vector3d(0, 0.3, 0), hip), Eigen::Vector3d(0.19 * std::cos(0.3), 0, 0));
}

TEST(CapturePoint, KnownValue) {
  // sqrt(0.3 / 9.81) * (1.5 - 0.5) along x; the vertical velocity error is projected away.
  const Eigen::Vector3d r = h::capture_point_step(0.3, 9.81, Eigen::Vector3d(1.5, -0.2, 0.7), Eigen::Vector3d(0.5, 0, 0));
  const double t = std::sqrt(0.3 / 9.81);
  expect_vec(r, Eigen::Vector3d(t * 1.0, t * -0.2, 0.0));
  expect_vec(h::capture_point_step(0.3, 9.81, Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(1, 1, 0)), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(h::capture_point_step(0.3, 9.81, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), 2.0).x(), 2 * t);
}

TEST(ImpulseScaling, ForcePerFoot) {
  expect_vec(h::impulse_scaling_force(9.0, 9.81, 1.0, 2), Eigen::Vector3d(0, 0, 9.0 * 9.81 / 2));
  expect_vec(h::impulse_scaling_force(9.0, 9.81, 1.0 / 0.3, 4), Eigen::Vector3d(0, 0, 9.0 * 9.81 / 0.3 / 4), 1e-9);
  expect_vec(h::impulse_scaling_force(9.0, 9.81, 1.0, 0), Eigen::Vector3d::Zero());
}

TEST(ImpulseScaling, GaitFactorsOfTable61) {
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("stand")), 1.0, 1e-12);
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("trot")), 1.0, 1e-12);
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("walking_trot")), 1.0, 1e-12);
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("amble")), 1.0, 1e-12);
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("pace")), 1.0, 1e-12);
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("pronk")), 1.0 / 0.3, 1e-12);
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("bound")), 1.0 / 0.8, 1e-12);
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("running_trot")), 1.0 / 0.4, 1e-12);
  // Rotary gallop: stance unions [0, 0.343] and [0.5, 0.843] of the cycle.
  EXPECT_NEAR(h::gait_impulse_factor(*find_gait("rotary_gallop")), 1.0 / 0.686, 1e-9);
}

TEST(ImpulseScaling, VerticalImpulseOverACycleIsWeight) {
  // Integrate the per-foot force over one cycle for each gait: the total impulse must be m g T_P.
  const double m = 9.0, g = 9.81;
  for (const GaitDef& gait : standard_gaits()) {
    if (gait.is_static()) continue;
    const double xi = h::gait_impulse_factor(gait);
    const int n = 20000;
    double impulse = 0.0;
    for (int j = 0; j < n; ++j) {
      const double phi0 = (j + 0.5) / n;
      int ns = 0;
      for (int i = 0; i < gait.num_legs; ++i) ns += std::fmod(phi0 + gait.offset[i], 1.0) < gait.switching_phase;
      impulse += ns * h::impulse_scaling_force(m, g, xi, ns).z() * gait.period_s / n;
    }
    EXPECT_NEAR(impulse, m * g * gait.period_s, 1e-3 * m * g * gait.period_s) << gait.name();
  }
}

TEST(CentripetalAcceleration, TurningLeftPullsLeft) {
  // 1 m/s forward, 2 rad/s left turn: m * omega x v = 9 * 2 along +y (towards the centre of the turn).
  expect_vec(h::centripetal_force(9.0, Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 0)), Eigen::Vector3d(0, 18, 0));
  // Moving left (+y) and turning right: the centre of the turn is at +x.
  expect_vec(h::centripetal_force(9.0, Eigen::Vector3d(0, 0, -2), Eigen::Vector3d(0, 1, 0)), Eigen::Vector3d(18, 0, 0));
}

namespace {
HeuristicParams params() {
  HeuristicParams p;
  p.step_trans_a1 = Eigen::Vector3d(0.1, 0.2, 5.0);
  p.step_trans_a0 = Eigen::Vector3d(0.01, -0.02, 1.0);
  p.step_turn_gain = 0.15;
  p.step_turn_a0 = Eigen::Vector3d(0.0, 0.005, 0.0);
  p.step_highspeed_a1 = Eigen::Vector3d(0.03, 0.04, 0.0);
  p.step_highspeed_a0 = Eigen::Vector3d(0.001, 0.0, 0.0);
  p.orient_a1 = Eigen::Vector2d(-0.339, 0.073);
  p.orient_a0 = Eigen::Vector2d(0.00027, -0.0475);
  p.periodic_b = Eigen::Vector2d(0.0, 0.023);
  p.periodic_c = Eigen::Vector2d(12.553, 12.553);
  p.periodic_d = Eigen::Vector2d(0.0, 2.999);
  p.height_a2 = -0.01;
  p.height_a1 = 0.002;
  p.height_a0 = 0.005;
  return p;
}
}  // namespace

TEST(TranslationalStepping, LinearInVelocityAndGroundProjected) {
  expect_vec(h::translational_step(params(), Eigen::Vector3d(1.0, -0.5, 3.0)), Eigen::Vector3d(0.11, -0.12, 0.0));
}

TEST(InPlaceTurning, StepsAlongTheTangentOfEachHip) {
  const HeuristicParams p = params();
  // FL hip (0.19, 0.049): z x hip = (-0.049, 0.19); left turn 2 rad/s moves the step that way.
  expect_vec(h::in_place_turning_step(p, 2.0, kHipFL), Eigen::Vector3d(0.15 * 2 * -0.049, 0.15 * 2 * 0.19 + 0.005, 0));
  // BR hip (-0.19, -0.049): the opposite tangent.
  expect_vec(h::in_place_turning_step(p, 2.0, Eigen::Vector3d(-0.19, -0.049, 0)),
             Eigen::Vector3d(0.15 * 2 * 0.049, 0.15 * 2 * -0.19 + 0.005, 0));
  // The step is perpendicular to the hip (minus the constant term).
  EXPECT_NEAR((h::in_place_turning_step(p, 1.3, kHipFL) - p.step_turn_a0).dot(kHipFL), 0.0, 1e-15);
}

TEST(HighSpeedTurning, UsesTheApproximatedCrossProduct) {
  // pdot = (2, 0.5, 0), yawdot = 1.5: (pdot_y yawdot, -pdot_x yawdot, 0) = (0.75, -3, 0).
  expect_vec(h::high_speed_turning_step(params(), Eigen::Vector3d(2.0, 0.5, 0.0), 1.5),
             Eigen::Vector3d(0.03 * 0.75 + 0.001, 0.04 * -3.0, 0.0));
  // With the analytic a1 = p_z / g (4.31), a forward right turn steps outwards (to the left).
  HeuristicParams p;
  p.step_highspeed_a1 = Eigen::Vector3d::Constant(0.3 / 9.81);
  EXPECT_GT(h::high_speed_turning_step(p, Eigen::Vector3d(2.0, 0, 0), -2.0).y(), 0.0);
}

TEST(OrientationCompensation, ThesisFits411And412) {
  const Eigen::Vector2d rp = h::orientation_compensation(params(), Eigen::Vector3d(1.5, -1.0, 0));
  EXPECT_NEAR(rp[0], -0.339 * -1.0 + 0.00027, 1e-15);
  EXPECT_NEAR(rp[1], 0.073 * 1.5 - 0.0475, 1e-15);
}

TEST(PeriodicOrientation, ThesisFit413) {
  for (double phi : {0.0, 0.1, 0.37, 0.9}) {
    const Eigen::Vector2d rp = h::periodic_orientation(params(), phi);
    EXPECT_NEAR(rp[0], 0.0, 1e-15);
    EXPECT_NEAR(rp[1], 0.023 * std::sin(12.553 * phi + 2.999), 1e-15);
  }
  // c = 4 pi: two identical halves per cycle (the diagonal pairs of a trot).
  HeuristicParams p = params();
  p.periodic_c = Eigen::Vector2d::Constant(4 * M_PI);
  EXPECT_NEAR(h::periodic_orientation(p, 0.1)[1], h::periodic_orientation(p, 0.6)[1], 1e-12);
}

TEST(HeightCompensation, Quadratic) {
  EXPECT_NEAR(h::height_compensation(params(), 2.0), -0.01 * 4 + 0.002 * 2 + 0.005, 1e-15);
  EXPECT_NEAR(h::height_compensation(params(), 0.0), 0.005, 1e-15);
}

TEST(HeuristicParams, RobotFilesLoad) {
  const HeuristicParams mc = load_heuristic_params("config/heuristics/mini_cheetah.yaml");
  EXPECT_EQ(mc.robot, "mini_cheetah");
  EXPECT_DOUBLE_EQ(mc.step_trans_a1.x(), 0.125);
  const HeuristicParams c3 = load_heuristic_params("config/heuristics/cheetah3.yaml");
  EXPECT_EQ(c3.robot, "cheetah3");
  EXPECT_DOUBLE_EQ(c3.orient_a1[0], -0.339);
  EXPECT_DOUBLE_EQ(c3.periodic_d[1], 2.999);
}

namespace {
std::string read_file(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
std::string load_error(const std::string& text) {
  try {
    parse_heuristic_params(text, "test.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(HeuristicParams, ErrorsNameTheKey) {
  const std::string good = read_file("config/heuristics/mini_cheetah.yaml");
  ASSERT_FALSE(good.empty());
  EXPECT_EQ(load_error(good), "");
  std::string missing = good;
  missing.replace(missing.find("  gain: 0.125"), 13, "  gian: 0.125");
  // A misspelt key is named as the unknown key it is, before the real one could be reported missing.
  EXPECT_NE(load_error(missing).find("key 'in_place_turning.gian': unknown key"), std::string::npos)
      << load_error(missing);
  std::string absent = good;
  absent.replace(absent.find("  gain: 0.125"), 13, "");
  EXPECT_NE(load_error(absent).find("key 'in_place_turning.gain': missing"), std::string::npos) << load_error(absent);
  std::string nan = good;
  nan.replace(nan.find("a2: -0.004"), 10, "a2: .nan  ");
  EXPECT_NE(load_error(nan).find("height_compensation.a2"), std::string::npos) << load_error(nan);
  std::string shortv = good;
  shortv.replace(shortv.find("b1: [0.0, 0.01]"), 15, "b1: [0.01]     ");
  EXPECT_NE(load_error(shortv).find("periodic_orientation.b1"), std::string::npos) << load_error(shortv);
  EXPECT_NE(load_error("robot: [").find("not valid YAML"), std::string::npos);
  try {
    load_heuristic_params("config/heuristics/no_such_robot.yaml");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_robot.yaml"), std::string::npos);
  }
}

TEST(HeuristicParams, ProvenanceMappingIsAcceptedAndIgnored) {
  // The extraction (python/cheetahrpc/extraction/embed.py) records where each value came from in a
  // `provenance:` mapping; the loader accepts exactly that key, reads nothing from it, and stays strict.
  const std::string good = read_file("config/heuristics/mini_cheetah.yaml");
  const std::string prov = good + "provenance:\n  tool: extract.py\n  commit: abc123\n"
                                  "  parameters: {translational_stepping.a1: {old: [0.125, 0.125, 0.0]}}\n";
  EXPECT_EQ(load_error(prov), "");
  const HeuristicParams a = parse_heuristic_params(good, "a.yaml"), b = parse_heuristic_params(prov, "b.yaml");
  EXPECT_EQ(a.step_trans_a1, b.step_trans_a1);
  EXPECT_EQ(a.height_a2, b.height_a2);
  EXPECT_EQ(a.periodic_d, b.periodic_d);
  EXPECT_EQ(b.enabled, HeuristicSet::all());
  EXPECT_NE(load_error(good + "provenance: extracted\n").find("key 'provenance': expected a mapping"),
            std::string::npos)
      << load_error(good + "provenance: extracted\n");
  EXPECT_NE(load_error(good + "provenence: {tool: x}\n").find("key 'provenence': unknown key"), std::string::npos);
  // Not a place for parameters: a block inside it changes nothing and is not an error either.
  const HeuristicParams c = parse_heuristic_params(good + "provenance: {height_compensation: {a2: 1.0}}\n", "c.yaml");
  EXPECT_EQ(c.height_a2, a.height_a2);
}

// ---- which heuristics are on: the file's `enabled` list and the one parser of a list given elsewhere ----

TEST(HeuristicSet, ShippedFilesHaveEveryHeuristicOn) {
  // No `enabled` key in the shipped files: they behave as before the switches existed.
  for (const char* f : {"config/heuristics/mini_cheetah.yaml", "config/heuristics/cheetah3.yaml"})
    EXPECT_EQ(load_heuristic_params(f).enabled, HeuristicSet::all()) << f;
  EXPECT_EQ(HeuristicParams().enabled, HeuristicSet::all());
  EXPECT_EQ(HeuristicSet(), HeuristicSet::all());
  EXPECT_EQ(HeuristicSet::all().names(),
            (std::vector<std::string>{"translational_stepping", "in_place_turning", "high_speed_turning",
                                      "capture_point", "orientation_compensation", "periodic_orientation",
                                      "height_compensation"}));
  EXPECT_TRUE(HeuristicSet::none().names().empty());
  for (int i = 0; i < kNumHeuristics; ++i) {
    const Heuristic h = static_cast<Heuristic>(i);
    EXPECT_TRUE(HeuristicSet::all().has(h));
    EXPECT_FALSE(HeuristicSet::none().has(h));
    EXPECT_FALSE(HeuristicSet::all().with(h, false).has(h));
    EXPECT_EQ(HeuristicSet::none().with(h, true).names(), std::vector<std::string>{heuristic_name(h)});
  }
}

namespace {
std::string with_enabled(const std::string& line) {
  std::string text = read_file("config/heuristics/mini_cheetah.yaml");
  const std::size_t at = text.find("robot: mini_cheetah\n");
  text.insert(at + std::string("robot: mini_cheetah\n").size(), line + "\n");
  return text;
}
}  // namespace

TEST(HeuristicSet, FileListSwitchesHeuristics) {
  const HeuristicParams p =
      parse_heuristic_params(with_enabled("enabled: [height_compensation, translational_stepping]"), "test.yaml");
  EXPECT_EQ(p.enabled.names(), (std::vector<std::string>{"translational_stepping", "height_compensation"}));
  // The parameters of a heuristic that is off are read all the same.
  EXPECT_DOUBLE_EQ(p.step_turn_gain, 0.125);
  EXPECT_DOUBLE_EQ(p.height_a2, -0.004);
  EXPECT_EQ(parse_heuristic_params(with_enabled("enabled: []"), "test.yaml").enabled, HeuristicSet::none());
  const HeuristicParams block = parse_heuristic_params(with_enabled("enabled:\n  - capture_point\n"), "test.yaml");
  EXPECT_EQ(block.enabled, HeuristicSet::none().with(Heuristic::kCapturePoint, true));
}

TEST(HeuristicSet, FileListErrorsNameTheLineAndTheValidNames) {
  const std::string text = with_enabled("enabled: [translational_steping]");
  const std::string line = std::to_string(1 + std::count(text.begin(), text.begin() + text.find("\nenabled:") + 1, '\n'));
  const std::string unknown = load_error(text);
  EXPECT_NE(unknown.find("test.yaml:" + line + ": key 'enabled': unknown heuristic 'translational_steping' (valid: "
                         "translational_stepping, in_place_turning, high_speed_turning, capture_point, "
                         "orientation_compensation, periodic_orientation, height_compensation; [] for none"),
            std::string::npos)
      << unknown;
  EXPECT_NE(load_error(with_enabled("enabled: [all]")).find("unknown heuristic 'all'"), std::string::npos);
  EXPECT_NE(load_error(with_enabled("enabled: [capture_point, capture_point]")).find("'capture_point' listed twice"),
            std::string::npos);
  const std::string scalar = load_error(with_enabled("enabled: capture_point"));
  EXPECT_NE(scalar.find("key 'enabled': expected a list of heuristic names"), std::string::npos) << scalar;
  EXPECT_NE(load_error(with_enabled("enabled: [{capture_point: true}]")).find("expected a list of heuristic names"),
            std::string::npos);
  EXPECT_NE(load_error(with_enabled("enabled: {capture_point: true}")).find("expected a list of heuristic names"),
            std::string::npos);
  // A misspelt key is still refused (the strictness the switches must not loosen).
  EXPECT_NE(load_error(with_enabled("enable: []")).find("key 'enable': unknown key (known: robot, enabled, "),
            std::string::npos);
}

TEST(HeuristicSet, ParsesAllNoneAndNameLists) {
  EXPECT_EQ(parse_heuristic_set("all"), HeuristicSet::all());
  EXPECT_EQ(parse_heuristic_set("none"), HeuristicSet::none());
  EXPECT_EQ(parse_heuristic_set("periodic_orientation"),
            HeuristicSet::none().with(Heuristic::kPeriodicOrientation, true));
  EXPECT_EQ(parse_heuristic_set("height_compensation,in_place_turning").names(),
            (std::vector<std::string>{"in_place_turning", "height_compensation"}));
  std::string every;
  for (const std::string& n : HeuristicSet::all().names()) every += (every.empty() ? "" : ",") + n;
  EXPECT_EQ(parse_heuristic_set(every), HeuristicSet::all());
}

TEST(HeuristicSet, BadListsAreRefusedNamingTheValidNames) {
  const std::string valid =
      "(valid: none, all, translational_stepping, in_place_turning, high_speed_turning, capture_point, "
      "orientation_compensation, periodic_orientation, height_compensation)";
  auto error = [](const std::string& spec) {
    try {
      parse_heuristic_set(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("translational"), "unknown heuristic 'translational' " + valid);
  EXPECT_EQ(error("None"), "unknown heuristic 'None' " + valid);
  EXPECT_EQ(error(""), "empty heuristic name in '' " + valid);
  EXPECT_EQ(error("capture_point,"), "empty heuristic name in 'capture_point,' " + valid);
  EXPECT_EQ(error("capture_point,,in_place_turning"), "empty heuristic name in 'capture_point,,in_place_turning' " + valid);
  EXPECT_EQ(error("capture_point, in_place_turning"), "unknown heuristic ' in_place_turning' " + valid);
  EXPECT_EQ(error("capture_point,capture_point"), "heuristic 'capture_point' listed twice");
  EXPECT_EQ(error("none,capture_point"), "'none' stands alone, not in a list of names " + valid);
}
