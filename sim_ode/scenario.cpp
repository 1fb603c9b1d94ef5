// Scenario YAML loader over the one config reader.  Unknown keys are errors too: a typo must not silently fall
// back to a default.  Optional keys default to the Scenario struct's initializers (sim_ode/scenario.h).
#include "sim_ode/scenario.h"

#include <algorithm>
#include <cmath>

#include "config/config_reader.h"

namespace cheetah {
namespace sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr config::Raise kRaise = &config::raise_as<ScenarioError>;

// The material keys of a map (ground, a patch); absent keys keep `base`.
ContactMaterial material(const config::Map& n, const ContactMaterial& base) {
  ContactMaterial m = base;
  m.mu = n.number("mu", 0.0, 10.0, base.mu);
  m.stiffness_N_per_m = n.number("stiffness_N_per_m", 1.0, 1e9, base.stiffness_N_per_m);
  m.damping_Ns_per_m = n.number("damping_Ns_per_m", 0.0, 1e7, base.damping_Ns_per_m);
  m.restitution = n.number("restitution", 0.0, 1.0, base.restitution);
  return m;
}

Box box(const config::Map& n) {
  Box b;
  b.center_W = n.vec<3>("center_W", -1e3, 1e3);
  b.size_m = n.vec<3>("size_m", 1e-4, 1e3);
  b.yaw_rad = n.number("yaw_deg", -360, 360, 0.0) * kDegToRad;
  return b;
}

Disturbance disturbance(const config::Map& n) {
  Disturbance d;
  d.time_s = n.number("time_s", 0.0, 1e6);
  const std::string type = n.text("type", "");
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  if (type == "impulse") {
    d.type = DisturbanceType::kTrunkImpulse;
    d.vector_W = n.vec<3>("impulse_W", -1e3, 1e3);
    d.point = n.vec<3>("point_B", -2, 2, zero);
  } else if (type == "force") {
    d.type = DisturbanceType::kTrunkForce;
    d.vector_W = n.vec<3>("force_W", -1e5, 1e5);
    d.point = n.vec<3>("point_B", -2, 2, zero);
    d.duration_s = n.number("duration_s", 0.0, 1e6, 0.0);
    if (d.duration_s <= 0.0) n.fail("duration_s", "expected a positive duration");
  } else if (type == "leg_impulse") {
    d.type = DisturbanceType::kLinkImpulse;
    d.vector_W = n.vec<3>("impulse_W", -1e3, 1e3);
    d.point = n.vec<3>("point_L", -2, 2, zero);
    d.leg = leg_index_from_name(n.text("leg", ""));
    if (d.leg < 0) n.fail("leg", "expected one of FR, FL, BR, BL");
    const std::string link = n.text("link", "shank");
    if (link == "abad") d.link = LegLink::kAbad;
    else if (link == "thigh") d.link = LegLink::kThigh;
    else if (link == "shank") d.link = LegLink::kShank;
    else n.fail("link", "expected one of abad, thigh, shank");
  } else {
    n.fail("type", "expected one of impulse, force, leg_impulse");
  }
  return d;
}

Scenario parse_document(const config::Document& doc) {
  Scenario s;
  s.source = doc.origin();
  if (doc.empty()) return s;
  const config::Map root = doc.root({"name", "gravity_W", "terrain", "ground", "friction_model", "patches",
                                     "platform", "sensors", "initial", "disturbances"});
  s.name = root.text("name", s.name);
  s.gravity_W = root.vec<3>("gravity_W", -100, 100, s.gravity_W);

  if (const auto t = root.optional_map("terrain", {"type", "slope_deg", "blocks", "stairs", "rough"})) {
    const std::string type = t->text("type", "flat");
    if (type == "flat") s.terrain = TerrainType::kFlat;
    else if (type == "slope") s.terrain = TerrainType::kSlope;
    else if (type == "blocks") s.terrain = TerrainType::kBlocks;
    else if (type == "stairs") s.terrain = TerrainType::kStairs;
    else if (type == "rough") s.terrain = TerrainType::kRough;
    else t->fail("type", "expected one of flat, slope, blocks, stairs, rough");
    if (s.terrain == TerrainType::kSlope) s.slope_angle_rad = t->number("slope_deg", -60, 60) * kDegToRad;
    else s.slope_angle_rad = t->number("slope_deg", -60, 60, 0.0) * kDegToRad;
    for (const config::Map& b : t->map_list("blocks", {"center_W", "size_m", "yaw_deg"}, 0, 100000))
      s.blocks.push_back(box(b));
    if (const auto st = t->optional_map("stairs", {"start_x_m", "step_height_m", "step_depth_m", "width_m",
                                                   "num_steps"})) {
      s.stairs.start_x_m = st->number("start_x_m", -100, 100, s.stairs.start_x_m);
      s.stairs.step_height_m = st->number("step_height_m", 0.001, 1.0, s.stairs.step_height_m);
      s.stairs.step_depth_m = st->number("step_depth_m", 0.01, 10.0, s.stairs.step_depth_m);
      s.stairs.width_m = st->number("width_m", 0.01, 100.0, s.stairs.width_m);
      s.stairs.num_steps = st->integer("num_steps", 1, 100, s.stairs.num_steps);
    }
    if (const auto ro = t->optional_map("rough", {"amplitude_m", "cell_m", "size_m", "seed"})) {
      s.rough.amplitude_m = ro->number("amplitude_m", 0.0, 1.0, s.rough.amplitude_m);
      s.rough.cell_m = ro->number("cell_m", 0.005, 1.0, s.rough.cell_m);
      s.rough.size_m = ro->number("size_m", 0.1, 100.0, s.rough.size_m);
      s.rough.seed = static_cast<unsigned>(ro->number("seed", 0, 4e9, s.rough.seed));
      if (s.rough.size_m / s.rough.cell_m > 2000) ro->fail("cell_m", "expected at most 2000 cells per side");
    }
  }
  if (const auto g = root.optional_map("ground", {"mu", "stiffness_N_per_m", "damping_Ns_per_m", "restitution"}))
    s.ground = material(*g, s.ground);
  const std::string fm = root.text("friction_model", "pyramid");
  if (fm == "pyramid") s.friction = FrictionModel::kPyramid;
  else if (fm == "inscribed_cone") s.friction = FrictionModel::kInscribedCone;
  else root.fail("friction_model", "expected pyramid or inscribed_cone");

  for (const config::Map& p : root.map_list(
           "patches", {"x_m", "y_m", "mu", "stiffness_N_per_m", "damping_Ns_per_m", "restitution"}, 0, 100000)) {
    MaterialPatch patch;
    const Eigen::Vector2d x = p.vec<2>("x_m", -1e3, 1e3);
    const Eigen::Vector2d y = p.vec<2>("y_m", -1e3, 1e3);
    if (x[0] >= x[1]) p.fail("x_m", "expected [min, max] with min < max");
    if (y[0] >= y[1]) p.fail("y_m", "expected [min, max] with min < max");
    patch.x_min_m = x[0];
    patch.x_max_m = x[1];
    patch.y_min_m = y[0];
    patch.y_max_m = y[1];
    patch.material = material(p, s.ground);
    s.patches.push_back(patch);
  }
  if (const auto pl =
          root.optional_map("platform", {"enabled", "size_m", "top_z_m", "amplitude_m", "frequency_hz"})) {
    s.platform.enabled = pl->flag("enabled", true);
    s.platform.size_m = pl->vec<3>("size_m", 0.01, 100, s.platform.size_m);
    s.platform.top_z_m = pl->number("top_z_m", -10, 10, s.platform.top_z_m);
    s.platform.amplitude_m = pl->vec<3>("amplitude_m", -1, 1, s.platform.amplitude_m);
    s.platform.frequency_hz = pl->number("frequency_hz", 0, 100, s.platform.frequency_hz);
  }
  if (const auto n = root.optional_map("sensors", {"accel_bias_B", "accel_noise_std", "gyro_bias_B",
                                                   "gyro_noise_std", "quat_noise_std_rad", "q_noise_std_rad",
                                                   "qd_noise_std_rad_s"})) {
    SensorNoise& z = s.noise;
    z.accel_bias_B = n->vec<3>("accel_bias_B", -10, 10, z.accel_bias_B);
    z.accel_noise_std = n->number("accel_noise_std", 0, 100, z.accel_noise_std);
    z.gyro_bias_B = n->vec<3>("gyro_bias_B", -10, 10, z.gyro_bias_B);
    z.gyro_noise_std = n->number("gyro_noise_std", 0, 10, z.gyro_noise_std);
    z.quat_noise_std_rad = n->number("quat_noise_std_rad", 0, 1, z.quat_noise_std_rad);
    z.q_noise_std_rad = n->number("q_noise_std_rad", 0, 1, z.q_noise_std_rad);
    z.qd_noise_std_rad_s = n->number("qd_noise_std_rad_s", 0, 100, z.qd_noise_std_rad_s);
  }
  if (const auto n =
          root.optional_map("initial", {"position_xy_W", "yaw_deg", "drop_height_m", "v_W", "omega_B"})) {
    InitialState& in = s.initial;
    in.position_xy_W = n->vec<2>("position_xy_W", -1e3, 1e3, in.position_xy_W);
    in.yaw_rad = n->number("yaw_deg", -360, 360, 0.0) * kDegToRad;
    in.drop_height_m = n->number("drop_height_m", 0, 10, in.drop_height_m);
    in.v_W = n->vec<3>("v_W", -20, 20, in.v_W);
    in.omega_B = n->vec<3>("omega_B", -50, 50, in.omega_B);
  }
  for (const config::Map& d : root.map_list("disturbances", {"time_s", "type", "impulse_W", "force_W", "point_B",
                                                             "point_L", "duration_s", "leg", "link"},
                                            0, 100000))
    s.disturbances.push_back(disturbance(d));
  std::stable_sort(s.disturbances.begin(), s.disturbances.end(),
                   [](const Disturbance& a, const Disturbance& b) { return a.time_s < b.time_s; });
  return s;
}

}  // namespace

int leg_index_from_name(const std::string& name) {
  static const char* const kNames[4] = {"FR", "FL", "BR", "BL"};
  for (int i = 0; i < 4; ++i)
    if (name == kNames[i]) return i;
  return -1;
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& origin) {
  return parse_document(config::Document::parse(yaml_text, origin, kRaise));
}

Scenario load_scenario(const std::string& path) { return parse_document(config::Document::load(path, kRaise)); }

}  // namespace sim
}  // namespace cheetah
