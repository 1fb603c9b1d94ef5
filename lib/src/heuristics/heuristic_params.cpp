// Heuristic parameter files (config/heuristics/*.yaml) over the one config reader.  Every key is required:
// the file is the one place the values live, and a typo must not silently fall back to a default.
#include "heuristics/heuristic_params.h"

#include "config/config_reader.h"
#include "model/robot_model.h"

namespace cheetah {
namespace {

HeuristicParams parse_document(const config::Document& doc) {
  const config::Map root =
      doc.root({"robot", "translational_stepping", "in_place_turning", "high_speed_turning", "capture_point",
                "orientation_compensation", "periodic_orientation", "height_compensation"});
  HeuristicParams p;
  p.robot = root.text("robot");

  const double big = 100.0;
  const config::Map t = root.map("translational_stepping", {"a1", "a0"});
  p.step_trans_a1 = t.vec<3>("a1", -big, big);
  p.step_trans_a0 = t.vec<3>("a0", -1.0, 1.0);
  const config::Map ip = root.map("in_place_turning", {"gain", "a0"});
  p.step_turn_gain = ip.number("gain", -big, big);
  p.step_turn_a0 = ip.vec<3>("a0", -1.0, 1.0);
  const config::Map hs = root.map("high_speed_turning", {"a1", "a0"});
  p.step_highspeed_a1 = hs.vec<3>("a1", -big, big);
  p.step_highspeed_a0 = hs.vec<3>("a0", -1.0, 1.0);
  const config::Map cp = root.map("capture_point", {"gain"});
  p.capture_point_gain = cp.number("gain", 0.0, 10.0);
  const config::Map oc = root.map("orientation_compensation", {"a1", "a0"});
  p.orient_a1 = oc.vec<2>("a1", -big, big);
  p.orient_a0 = oc.vec<2>("a0", -1.0, 1.0);
  const config::Map po = root.map("periodic_orientation", {"b1", "c1", "d1"});
  p.periodic_b = po.vec<2>("b1", -1.0, 1.0);
  p.periodic_c = po.vec<2>("c1", -1000.0, 1000.0);
  p.periodic_d = po.vec<2>("d1", -1000.0, 1000.0);
  const config::Map hc = root.map("height_compensation", {"a2", "a1", "a0"});
  p.height_a2 = hc.number("a2", -big, big);
  p.height_a1 = hc.number("a1", -big, big);
  p.height_a0 = hc.number("a0", -1.0, 1.0);
  return p;
}

constexpr config::Raise kRaise = &config::raise_as<ModelError>;

}  // namespace

HeuristicParams load_heuristic_params(const std::string& path) {
  return parse_document(config::Document::load(path, kRaise));
}

HeuristicParams parse_heuristic_params(const std::string& yaml_text, const std::string& origin) {
  return parse_document(config::Document::parse(yaml_text, origin, kRaise));
}

}  // namespace cheetah
