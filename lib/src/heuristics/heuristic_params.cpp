// Heuristic parameter files (config/heuristics/*.yaml) over the one config reader.  Every key is required:
// the file is the one place the values live, and a typo must not silently fall back to a default.
#include "heuristics/heuristic_params.h"

#include <array>
#include <optional>
#include <stdexcept>

#include "config/config_reader.h"
#include "model/robot_model.h"

namespace cheetah {
namespace {

// In Heuristic order; each is the name of its parameter block.
constexpr std::array<const char*, kNumHeuristics> kNames = {
    "translational_stepping",   "in_place_turning",     "high_speed_turning",  "capture_point",
    "orientation_compensation", "periodic_orientation", "height_compensation"};

const char* block(Heuristic h) { return kNames[static_cast<int>(h)]; }

std::optional<Heuristic> heuristic_from_name(const std::string& name) {
  for (int i = 0; i < kNumHeuristics; ++i)
    if (name == kNames[i]) return static_cast<Heuristic>(i);
  return std::nullopt;
}

std::string valid_names(bool with_all_none) {
  std::string s = with_all_none ? "none, all" : "";
  for (const char* n : kNames) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

// Adds the heuristic `name` to *set, or returns why it cannot (unknown, listed twice); "" on success.
std::string add_name(const std::string& name, const std::string& valid, HeuristicSet* set) {
  const std::optional<Heuristic> h = heuristic_from_name(name);
  if (!h) return "unknown heuristic '" + name + "' (valid: " + valid + ")";
  if (set->has(*h)) return "heuristic '" + name + "' listed twice";
  *set = set->with(*h, true);
  return "";
}

HeuristicSet parse_enabled(const config::Map& root) {
  const YAML::Node n = root.node("enabled");
  if (!n) return HeuristicSet::all();
  const std::string valid = valid_names(false) + "; [] for none, no key for all";
  if (!n.IsSequence()) root.fail("enabled", "expected a list of heuristic names (valid: " + valid + ")");
  HeuristicSet set = HeuristicSet::none();
  for (const YAML::Node& item : n) {
    if (!item.IsScalar()) root.fail("enabled", "expected a list of heuristic names (valid: " + valid + ")");
    const std::string why = add_name(item.Scalar(), valid, &set);
    if (!why.empty()) root.fail("enabled", why);
  }
  return set;
}

HeuristicParams parse_document(const config::Document& doc) {
  static_assert(kNumHeuristics == 7, "one parameter block per heuristic");
  const config::Map root = doc.root({"robot", "enabled", "provenance", kNames[0], kNames[1], kNames[2], kNames[3],
                                     kNames[4], kNames[5], kNames[6]});
  HeuristicParams p;
  p.robot = root.text("robot");
  p.enabled = parse_enabled(root);
  // Where the values came from (written by the extraction, python/cheetahrpc/extraction/embed.py): a record
  // for people, never read.  Only a mapping, so that a stray scalar is not mistaken for one.
  if (const YAML::Node prov = root.node("provenance"); prov && !prov.IsMap())
    root.fail("provenance", "expected a mapping (a record of where the values came from; not read)");

  const double big = 100.0;
  const config::Map t = root.map(block(Heuristic::kTranslationalStepping), {"a1", "a0"});
  p.step_trans_a1 = t.vec<3>("a1", -big, big);
  p.step_trans_a0 = t.vec<3>("a0", -1.0, 1.0);
  const config::Map ip = root.map(block(Heuristic::kInPlaceTurning), {"gain", "a0"});
  p.step_turn_gain = ip.number("gain", -big, big);
  p.step_turn_a0 = ip.vec<3>("a0", -1.0, 1.0);
  const config::Map hs = root.map(block(Heuristic::kHighSpeedTurning), {"a1", "a0"});
  p.step_highspeed_a1 = hs.vec<3>("a1", -big, big);
  p.step_highspeed_a0 = hs.vec<3>("a0", -1.0, 1.0);
  const config::Map cp = root.map(block(Heuristic::kCapturePoint), {"gain"});
  p.capture_point_gain = cp.number("gain", 0.0, 10.0);
  const config::Map oc = root.map(block(Heuristic::kOrientationCompensation), {"a1", "a0"});
  p.orient_a1 = oc.vec<2>("a1", -big, big);
  p.orient_a0 = oc.vec<2>("a0", -1.0, 1.0);
  const config::Map po = root.map(block(Heuristic::kPeriodicOrientation), {"b1", "c1", "d1"});
  p.periodic_b = po.vec<2>("b1", -1.0, 1.0);
  p.periodic_c = po.vec<2>("c1", -1000.0, 1000.0);
  p.periodic_d = po.vec<2>("d1", -1000.0, 1000.0);
  const config::Map hc = root.map(block(Heuristic::kHeightCompensation), {"a2", "a1", "a0"});
  p.height_a2 = hc.number("a2", -big, big);
  p.height_a1 = hc.number("a1", -big, big);
  p.height_a0 = hc.number("a0", -1.0, 1.0);
  return p;
}

constexpr config::Raise kRaise = &config::raise_as<ModelError>;

}  // namespace

const char* heuristic_name(Heuristic h) {
  const int i = static_cast<int>(h);
  return i >= 0 && i < kNumHeuristics ? kNames[i] : "unknown";
}

std::vector<std::string> HeuristicSet::names() const {
  std::vector<std::string> out;
  for (int i = 0; i < kNumHeuristics; ++i)
    if (has(static_cast<Heuristic>(i))) out.emplace_back(kNames[i]);
  return out;
}

HeuristicSet parse_heuristic_set(const std::string& spec) {
  if (spec == "all") return HeuristicSet::all();
  if (spec == "none") return HeuristicSet::none();
  const std::string valid = valid_names(true);
  HeuristicSet set = HeuristicSet::none();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = spec.find(',', start);
    const std::string item = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw std::invalid_argument("empty heuristic name in '" + spec + "' (valid: " + valid + ")");
    if (item == "all" || item == "none")
      throw std::invalid_argument("'" + item + "' stands alone, not in a list of names (valid: " + valid + ")");
    const std::string why = add_name(item, valid, &set);
    if (!why.empty()) throw std::invalid_argument(why);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return set;
}

HeuristicParams load_heuristic_params(const std::string& path) {
  return parse_document(config::Document::load(path, kRaise));
}

HeuristicParams parse_heuristic_params(const std::string& yaml_text, const std::string& origin) {
  return parse_document(config::Document::parse(yaml_text, origin, kRaise));
}

}  // namespace cheetah
