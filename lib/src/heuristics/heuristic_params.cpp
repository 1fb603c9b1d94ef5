// Heuristic parameter files (config/heuristics/*.yaml).  Every key is required: the file is the one place
// the values live, and a typo must not silently fall back to a default.
#include "heuristics/heuristic_params.h"

#include "heuristics/config_reader.h"

namespace cheetah {
namespace {

HeuristicParams parse_node(const YAML::Node& root, const std::string& origin) {
  config::Reader r(origin);
  HeuristicParams p;
  YAML::Node name = r.child(root, "", "robot");
  if (!name.IsScalar()) r.fail("robot", "a name");
  p.robot = name.as<std::string>();

  const double big = 100.0;
  YAML::Node t = r.child(root, "", "translational_stepping");
  p.step_trans_a1 = r.vec<3>(t, "translational_stepping", "a1", -big, big);
  p.step_trans_a0 = r.vec<3>(t, "translational_stepping", "a0", -1.0, 1.0);
  YAML::Node ip = r.child(root, "", "in_place_turning");
  p.step_turn_gain = r.number(ip, "in_place_turning", "gain", -big, big);
  p.step_turn_a0 = r.vec<3>(ip, "in_place_turning", "a0", -1.0, 1.0);
  YAML::Node hs = r.child(root, "", "high_speed_turning");
  p.step_highspeed_a1 = r.vec<3>(hs, "high_speed_turning", "a1", -big, big);
  p.step_highspeed_a0 = r.vec<3>(hs, "high_speed_turning", "a0", -1.0, 1.0);
  YAML::Node cp = r.child(root, "", "capture_point");
  p.capture_point_gain = r.number(cp, "capture_point", "gain", 0.0, 10.0);
  YAML::Node oc = r.child(root, "", "orientation_compensation");
  p.orient_a1 = r.vec<2>(oc, "orientation_compensation", "a1", -big, big);
  p.orient_a0 = r.vec<2>(oc, "orientation_compensation", "a0", -1.0, 1.0);
  YAML::Node po = r.child(root, "", "periodic_orientation");
  p.periodic_b = r.vec<2>(po, "periodic_orientation", "b1", -1.0, 1.0);
  p.periodic_c = r.vec<2>(po, "periodic_orientation", "c1", -1000.0, 1000.0);
  p.periodic_d = r.vec<2>(po, "periodic_orientation", "d1", -1000.0, 1000.0);
  YAML::Node hc = r.child(root, "", "height_compensation");
  p.height_a2 = r.number(hc, "height_compensation", "a2", -big, big);
  p.height_a1 = r.number(hc, "height_compensation", "a1", -big, big);
  p.height_a0 = r.number(hc, "height_compensation", "a0", -1.0, 1.0);
  return p;
}

}  // namespace

HeuristicParams load_heuristic_params(const std::string& path) {
  return parse_node(config::load_yaml_file(path), path);
}

HeuristicParams parse_heuristic_params(const std::string& yaml_text, const std::string& origin) {
  return parse_node(config::load_yaml_text(yaml_text, origin), origin);
}

}  // namespace cheetah
