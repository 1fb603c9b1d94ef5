// Controller files (config/controller/*.yaml) over the one config reader.  Every gain is required (the file is
// where the values live; the struct's initializers equal config/controller/mini_cheetah.yaml, test/config
// checks it); the `estimator:` section is optional (absent: the estimator's compiled-in defaults).  The RPC and
// heuristics files it names are resolved relative to the controller file's folder.
#include "control/controller_config.h"

#include "config/config_reader.h"
#include "estimation/estimator_config.h"
#include "model/robot_model.h"

namespace cheetah::control {
namespace {

constexpr config::Raise kRaise = &config::raise_as<ModelError>;

LinearLawParams read_law(const config::Map& m) {
  LinearLawParams p;
  p.k0 = m.number("k0", 0.0, 10.0);
  p.k1 = m.number("k1", 0.0, 10.0);
  p.v_min = m.number("v_min", 0.0, 10.0);
  p.max_step_a0 = m.number("max_step_a0", 0.0, 1.0);
  p.max_step_a1 = m.number("max_step_a1", 0.0, 1.0);
  p.range_a0 = m.number("range_a0", 0.0, 10.0);
  p.range_a1 = m.number("range_a1", 0.0, 10.0);
  return p;
}

// `adaptation:` (required): `enabled: [pitch, stepping]` ([] = off) and one block of gains per law.
void read_adaptation(const config::Map& root, AdaptationConfig* a) {
  const config::Map ad = root.map("adaptation", {"enabled", "pitch", "stepping"});
  const YAML::Node n = ad.node("enabled");
  const std::string valid = "a list of pitch, stepping; [] for none";
  if (!n) ad.fail("enabled", "missing (" + valid + ")");
  if (!n.IsSequence()) ad.fail("enabled", "expected " + valid);
  std::string spec;
  for (const YAML::Node& item : n) {
    if (!item.IsScalar()) ad.fail("enabled", "expected " + valid);
    spec += (spec.empty() ? "" : ",") + item.Scalar();
  }
  try {
    parse_adaptation_list(spec.empty() ? "none" : spec, a);
  } catch (const std::invalid_argument& e) {
    ad.fail("enabled", e.what());
  }
  const std::initializer_list<const char*> keys = {"k0",          "k1",       "v_min",   "max_step_a0",
                                                   "max_step_a1", "range_a0", "range_a1"};
  a->pitch_law = read_law(ad.map("pitch", keys));
  a->stepping_law = read_law(ad.map("stepping", keys));
}

ControllerConfig parse_document(const config::Document& doc) {
  const config::Map root = doc.root(
      {"stand_up", "damping", "stance", "swing", "tracking", "command", "gait", "adaptation", "safety", "files",
       "estimator"});
  ControllerConfig c;
  const config::Map su = root.map("stand_up", {"time", "kp", "kd", "handover_tilt"});
  c.stand_up_time_s = su.number("time", 0.05, 10);
  c.stand_up_handover_tilt_rad = su.number("handover_tilt", 0.01, 1.0);
  c.stand_up_kp = su.number("kp", 0, 5000);
  c.stand_up_kd = su.number("kd", 0, 500);
  c.damping_kd = root.map("damping", {"kd"}).number("kd", 0, 500);
  c.stance_kd = root.map("stance", {"kd"}).number("kd", 0, 500);
  const config::Map sw =
      root.map("swing", {"kp", "kd", "height", "omega", "zeta", "seek_speed", "seek_depth", "min_foot_gap"});
  c.swing_kp = sw.number("kp", 0, 5000);
  c.swing_kd = sw.number("kd", 0, 500);
  c.swing_height_m = sw.number("height", 0.0, 1.0);
  c.swing_omega = sw.number("omega", 0.0, 500.0);
  c.swing_zeta = sw.number("zeta", 0.0, 10.0);
  c.seek_speed_mps = sw.number("seek_speed", 0.0, 10.0);
  c.seek_depth_m = sw.number("seek_depth", 0.0, 1.0);
  c.min_foot_gap_m = sw.number("min_foot_gap", 0.0, 1.0);
  const config::Map tr =
      root.map("tracking", {"kp_position", "kd_velocity", "kp_orientation", "kd_rate", "max_correction"});
  c.tracking.kp_p = tr.vec<3>("kp_position", 0.0, 1e4);
  c.tracking.kd_v = tr.vec<3>("kd_velocity", 0.0, 1e3);
  c.tracking.kp_theta = tr.vec<3>("kp_orientation", 0.0, 1e4);
  c.tracking.kd_rate = tr.vec<3>("kd_rate", 0.0, 1e3);
  c.tracking.max_correction_N = tr.number("max_correction", 0.0, 1e4);
  const config::Map cmd = root.map("command", {"max_accel", "max_yaw_accel", "max_speed", "max_yaw_rate",
                                               "hold_radius", "hold_leak", "hold_max_speed"});
  c.max_accel_mps2 = cmd.number("max_accel", 0.01, 100);
  c.max_yaw_accel_rps2 = cmd.number("max_yaw_accel", 0.01, 100);
  c.max_speed_mps = cmd.number("max_speed", 0.0, 20);
  c.max_yaw_rate_rps = cmd.number("max_yaw_rate", 0.0, 20);
  c.hold_radius_m = cmd.number("hold_radius", 0.0, 10.0);
  c.hold_leak_s = cmd.number("hold_leak", 0.0, 1000.0);
  c.hold_max_speed_mps = cmd.number("hold_max_speed", 0.0, 100.0);
  const config::Map ga = root.map("gait", {"period_adaptation", "alpha_max", "period_min"});
  if (!ga.has("period_adaptation")) ga.fail("period_adaptation", "missing (true or false)");
  c.period_adaptation = ga.flag("period_adaptation", false);
  c.alpha_max_rad = ga.number("alpha_max", 0.01, 1.5);
  c.period_min_s = ga.number("period_min", 0.05, 5.0);
  read_adaptation(root, &c.adaptation);
  const config::Map sf = root.map("safety", {"leg_timeout", "max_tilt"});
  c.leg_timeout_s = sf.number("leg_timeout", 0.001, 1.0);
  c.max_tilt_rad = sf.number("max_tilt", 0.1, 3.2);
  const config::Map fl = root.map("files", {"rpc", "heuristics"});
  c.rpc_config = fl.file_path("rpc");
  c.heuristics = fl.file_path("heuristics");
  c.estimator = read_estimator_params(root, "estimator");
  return c;
}

}  // namespace

PlanTrackingGains shipped_tracking_gains() {
  PlanTrackingGains g;
  g.kp_p = Eigen::Vector3d(0.0, 0.0, 50.0);
  g.kd_v = Eigen::Vector3d(2.0, 2.0, 20.0);
  g.kp_theta = Eigen::Vector3d(400.0, 400.0, 0.0);
  g.kd_rate = Eigen::Vector3d(40.0, 40.0, 5.0);
  g.max_correction_N = 100.0;
  return g;
}

ControllerConfig parse_controller_config(const std::string& text, const std::string& origin) {
  return parse_document(config::Document::parse(text, origin, kRaise));
}

ControllerConfig load_controller_config(const std::string& path) {
  return parse_document(config::Document::load(path, kRaise));
}

}  // namespace cheetah::control
