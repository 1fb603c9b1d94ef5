// Scenario YAML loader.  Unknown keys are errors too: a typo must not silently fall back to a default.
#include "sim_ode/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace cheetah {
namespace sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw ScenarioError(origin_ + ": key '" + key + "': expected " + expected);
  }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  // Rejects keys of a mapping that are not in `allowed`.
  void only_keys(const YAML::Node& map, const std::string& key, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(key.empty() ? "(top level)" : key, "a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(join(key, k), "one of the known keys (" + list + ")");
      }
    }
  }

  double number(const YAML::Node& map, const std::string& pkey, const std::string& key, double lo, double hi,
                double fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    const std::string full = join(pkey, key);
    double v = 0.0;
    try {
      if (!n.IsScalar()) fail(full, "a number");
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(full, "a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "a number in [" << lo << ", " << hi << "], got " << n.Scalar();
      fail(full, os.str());
    }
    return v;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vec(const YAML::Node& map, const std::string& pkey, const std::string& key,
                                  double lo, double hi, const Eigen::Matrix<double, N, 1>& fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    const std::string full = join(pkey, key);
    std::ostringstream expected;
    expected << "a list of " << N << " numbers in [" << lo << ", " << hi << "]";
    if (!n.IsSequence() || n.size() != N) fail(full, expected.str());
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(full, expected.str());
      }
      if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi) fail(full, expected.str());
    }
    return v;
  }

  std::string text(const YAML::Node& map, const std::string& pkey, const std::string& key,
                   const std::string& fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    if (!n.IsScalar()) fail(join(pkey, key), "a string");
    return n.Scalar();
  }

  bool flag(const YAML::Node& map, const std::string& pkey, const std::string& key, bool fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(join(pkey, key), "true or false");
    }
  }

  ContactMaterial material(const YAML::Node& n, const std::string& key, const ContactMaterial& base) const {
    only_keys(n, key, {"mu", "stiffness_N_per_m", "damping_Ns_per_m", "restitution"});
    ContactMaterial m = base;
    m.mu = number(n, key, "mu", 0.0, 10.0, base.mu);
    m.stiffness_N_per_m = number(n, key, "stiffness_N_per_m", 1.0, 1e9, base.stiffness_N_per_m);
    m.damping_Ns_per_m = number(n, key, "damping_Ns_per_m", 0.0, 1e7, base.damping_Ns_per_m);
    m.restitution = number(n, key, "restitution", 0.0, 1.0, base.restitution);
    return m;
  }

  Box box(const YAML::Node& n, const std::string& key) const {
    only_keys(n, key, {"center_W", "size_m", "yaw_deg"});
    if (!n["center_W"]) fail(join(key, "center_W"), "a list of 3 numbers (missing)");
    if (!n["size_m"]) fail(join(key, "size_m"), "a list of 3 numbers (missing)");
    Box b;
    b.center_W = vec<3>(n, key, "center_W", -1e3, 1e3, b.center_W);
    b.size_m = vec<3>(n, key, "size_m", 1e-4, 1e3, b.size_m);
    b.yaw_rad = number(n, key, "yaw_deg", -360, 360, 0.0) * kDegToRad;
    return b;
  }

  Disturbance disturbance(const YAML::Node& n, const std::string& key) const {
    only_keys(n, key, {"time_s", "type", "impulse_W", "force_W", "point_B", "point_L", "duration_s", "leg",
                       "link"});
    Disturbance d;
    if (!n["time_s"]) fail(join(key, "time_s"), "a number (missing)");
    d.time_s = number(n, key, "time_s", 0.0, 1e6, 0.0);
    const std::string type = text(n, key, "type", "");
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    if (type == "impulse") {
      d.type = DisturbanceType::kTrunkImpulse;
      if (!n["impulse_W"]) fail(join(key, "impulse_W"), "a list of 3 numbers (missing)");
      d.vector_W = vec<3>(n, key, "impulse_W", -1e3, 1e3, zero);
      d.point = vec<3>(n, key, "point_B", -2, 2, zero);
    } else if (type == "force") {
      d.type = DisturbanceType::kTrunkForce;
      if (!n["force_W"]) fail(join(key, "force_W"), "a list of 3 numbers (missing)");
      d.vector_W = vec<3>(n, key, "force_W", -1e5, 1e5, zero);
      d.point = vec<3>(n, key, "point_B", -2, 2, zero);
      d.duration_s = number(n, key, "duration_s", 0.0, 1e6, 0.0);
      if (d.duration_s <= 0.0) fail(join(key, "duration_s"), "a positive duration");
    } else if (type == "leg_impulse") {
      d.type = DisturbanceType::kLinkImpulse;
      if (!n["impulse_W"]) fail(join(key, "impulse_W"), "a list of 3 numbers (missing)");
      d.vector_W = vec<3>(n, key, "impulse_W", -1e3, 1e3, zero);
      d.point = vec<3>(n, key, "point_L", -2, 2, zero);
      const std::string leg = text(n, key, "leg", "");
      d.leg = leg_index_from_name(leg);
      if (d.leg < 0) fail(join(key, "leg"), "one of FR, FL, BR, BL");
      const std::string link = text(n, key, "link", "shank");
      if (link == "abad") d.link = LegLink::kAbad;
      else if (link == "thigh") d.link = LegLink::kThigh;
      else if (link == "shank") d.link = LegLink::kShank;
      else fail(join(key, "link"), "one of abad, thigh, shank");
    } else {
      fail(join(key, "type"), "one of impulse, force, leg_impulse");
    }
    return d;
  }

  std::string origin_;
};

}  // namespace

int leg_index_from_name(const std::string& name) {
  static const char* const kNames[4] = {"FR", "FL", "BR", "BL"};
  for (int i = 0; i < 4; ++i)
    if (name == kNames[i]) return i;
  return -1;
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": not valid YAML: " + e.what());
  }
  const Reader r(origin);
  Scenario s;
  s.source = origin;
  if (!root || root.IsNull()) return s;
  r.only_keys(root, "", {"name", "gravity_W", "terrain", "ground", "friction_model", "patches", "platform",
                         "sensors", "initial", "disturbances"});
  s.name = r.text(root, "", "name", s.name);
  s.gravity_W = r.vec<3>(root, "", "gravity_W", -100, 100, s.gravity_W);

  if (const YAML::Node t = root["terrain"]) {
    r.only_keys(t, "terrain", {"type", "slope_deg", "blocks", "stairs", "rough"});
    const std::string type = r.text(t, "terrain", "type", "flat");
    if (type == "flat") s.terrain = TerrainType::kFlat;
    else if (type == "slope") s.terrain = TerrainType::kSlope;
    else if (type == "blocks") s.terrain = TerrainType::kBlocks;
    else if (type == "stairs") s.terrain = TerrainType::kStairs;
    else if (type == "rough") s.terrain = TerrainType::kRough;
    else r.fail("terrain.type", "one of flat, slope, blocks, stairs, rough");
    s.slope_angle_rad = r.number(t, "terrain", "slope_deg", -60, 60, 0.0) * kDegToRad;
    if (s.terrain == TerrainType::kSlope && !t["slope_deg"]) r.fail("terrain.slope_deg", "a number (missing)");
    if (const YAML::Node b = t["blocks"]) {
      if (!b.IsSequence()) r.fail("terrain.blocks", "a list of boxes");
      for (size_t i = 0; i < b.size(); ++i) s.blocks.push_back(r.box(b[i], "terrain.blocks[" + std::to_string(i) + "]"));
    }
    if (const YAML::Node st = t["stairs"]) {
      const std::string k = "terrain.stairs";
      r.only_keys(st, k, {"start_x_m", "step_height_m", "step_depth_m", "width_m", "num_steps"});
      s.stairs.start_x_m = r.number(st, k, "start_x_m", -100, 100, s.stairs.start_x_m);
      s.stairs.step_height_m = r.number(st, k, "step_height_m", 0.001, 1.0, s.stairs.step_height_m);
      s.stairs.step_depth_m = r.number(st, k, "step_depth_m", 0.01, 10.0, s.stairs.step_depth_m);
      s.stairs.width_m = r.number(st, k, "width_m", 0.01, 100.0, s.stairs.width_m);
      s.stairs.num_steps = static_cast<int>(r.number(st, k, "num_steps", 1, 100, s.stairs.num_steps));
    }
    if (const YAML::Node ro = t["rough"]) {
      const std::string k = "terrain.rough";
      r.only_keys(ro, k, {"amplitude_m", "cell_m", "size_m", "seed"});
      s.rough.amplitude_m = r.number(ro, k, "amplitude_m", 0.0, 1.0, s.rough.amplitude_m);
      s.rough.cell_m = r.number(ro, k, "cell_m", 0.005, 1.0, s.rough.cell_m);
      s.rough.size_m = r.number(ro, k, "size_m", 0.1, 100.0, s.rough.size_m);
      s.rough.seed = static_cast<unsigned>(r.number(ro, k, "seed", 0, 4e9, s.rough.seed));
      if (s.rough.size_m / s.rough.cell_m > 2000) r.fail(k + ".cell_m", "at most 2000 cells per side");
    }
  }
  if (const YAML::Node g = root["ground"]) s.ground = r.material(g, "ground", s.ground);
  const std::string fm = r.text(root, "", "friction_model", "pyramid");
  if (fm == "pyramid") s.friction = FrictionModel::kPyramid;
  else if (fm == "inscribed_cone") s.friction = FrictionModel::kInscribedCone;
  else r.fail("friction_model", "pyramid or inscribed_cone");

  if (const YAML::Node p = root["patches"]) {
    if (!p.IsSequence()) r.fail("patches", "a list of patches");
    for (size_t i = 0; i < p.size(); ++i) {
      const std::string k = "patches[" + std::to_string(i) + "]";
      r.only_keys(p[i], k, {"x_m", "y_m", "mu", "stiffness_N_per_m", "damping_Ns_per_m", "restitution"});
      if (!p[i]["x_m"] || !p[i]["y_m"]) r.fail(k + (p[i]["x_m"] ? ".y_m" : ".x_m"), "[min, max] (missing)");
      MaterialPatch patch;
      const Eigen::Vector2d x = r.vec<2>(p[i], k, "x_m", -1e3, 1e3, Eigen::Vector2d::Zero());
      const Eigen::Vector2d y = r.vec<2>(p[i], k, "y_m", -1e3, 1e3, Eigen::Vector2d::Zero());
      if (x[0] >= x[1]) r.fail(k + ".x_m", "[min, max] with min < max");
      if (y[0] >= y[1]) r.fail(k + ".y_m", "[min, max] with min < max");
      patch.x_min_m = x[0];
      patch.x_max_m = x[1];
      patch.y_min_m = y[0];
      patch.y_max_m = y[1];
      YAML::Node mat;
      for (const char* key : {"mu", "stiffness_N_per_m", "damping_Ns_per_m", "restitution"})
        if (p[i][key]) mat[key] = p[i][key];
      patch.material = mat.size() ? r.material(mat, k, s.ground) : s.ground;
      s.patches.push_back(patch);
    }
  }
  if (const YAML::Node pl = root["platform"]) {
    const std::string k = "platform";
    r.only_keys(pl, k, {"enabled", "size_m", "top_z_m", "amplitude_m", "frequency_hz"});
    s.platform.enabled = r.flag(pl, k, "enabled", true);
    s.platform.size_m = r.vec<3>(pl, k, "size_m", 0.01, 100, s.platform.size_m);
    s.platform.top_z_m = r.number(pl, k, "top_z_m", -10, 10, s.platform.top_z_m);
    s.platform.amplitude_m = r.vec<3>(pl, k, "amplitude_m", -1, 1, s.platform.amplitude_m);
    s.platform.frequency_hz = r.number(pl, k, "frequency_hz", 0, 100, s.platform.frequency_hz);
  }
  if (const YAML::Node n = root["sensors"]) {
    const std::string k = "sensors";
    r.only_keys(n, k, {"accel_bias_B", "accel_noise_std", "gyro_bias_B", "gyro_noise_std", "quat_noise_std_rad",
                       "q_noise_std_rad", "qd_noise_std_rad_s"});
    SensorNoise& z = s.noise;
    z.accel_bias_B = r.vec<3>(n, k, "accel_bias_B", -10, 10, z.accel_bias_B);
    z.accel_noise_std = r.number(n, k, "accel_noise_std", 0, 100, z.accel_noise_std);
    z.gyro_bias_B = r.vec<3>(n, k, "gyro_bias_B", -10, 10, z.gyro_bias_B);
    z.gyro_noise_std = r.number(n, k, "gyro_noise_std", 0, 10, z.gyro_noise_std);
    z.quat_noise_std_rad = r.number(n, k, "quat_noise_std_rad", 0, 1, z.quat_noise_std_rad);
    z.q_noise_std_rad = r.number(n, k, "q_noise_std_rad", 0, 1, z.q_noise_std_rad);
    z.qd_noise_std_rad_s = r.number(n, k, "qd_noise_std_rad_s", 0, 100, z.qd_noise_std_rad_s);
  }
  if (const YAML::Node n = root["initial"]) {
    const std::string k = "initial";
    r.only_keys(n, k, {"position_xy_W", "yaw_deg", "drop_height_m", "v_W", "omega_B"});
    InitialState& in = s.initial;
    in.position_xy_W = r.vec<2>(n, k, "position_xy_W", -1e3, 1e3, in.position_xy_W);
    in.yaw_rad = r.number(n, k, "yaw_deg", -360, 360, 0.0) * kDegToRad;
    in.drop_height_m = r.number(n, k, "drop_height_m", 0, 10, in.drop_height_m);
    in.v_W = r.vec<3>(n, k, "v_W", -20, 20, in.v_W);
    in.omega_B = r.vec<3>(n, k, "omega_B", -50, 50, in.omega_B);
  }
  if (const YAML::Node d = root["disturbances"]) {
    if (!d.IsSequence()) r.fail("disturbances", "a list of disturbances");
    for (size_t i = 0; i < d.size(); ++i)
      s.disturbances.push_back(r.disturbance(d[i], "disturbances[" + std::to_string(i) + "]"));
    std::stable_sort(s.disturbances.begin(), s.disturbances.end(),
                     [](const Disturbance& a, const Disturbance& b) { return a.time_s < b.time_s; });
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path);
}

}  // namespace sim
}  // namespace cheetah
