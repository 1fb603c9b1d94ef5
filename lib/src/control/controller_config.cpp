#include "control/controller_config.h"

#include <fstream>
#include <sstream>

#include "heuristics/config_reader.h"

namespace cheetah::control {

ControllerConfig parse_controller_config(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ModelError(origin + ": not valid YAML: " + e.what());
  }
  if (!root || !root.IsMap()) throw ModelError(origin + ": expected a YAML mapping at the top level");
  const config::Reader r(origin);
  auto section = [&](const char* name) { return r.child(root, "", name); };
  ControllerConfig c;
  const YAML::Node su = section("stand_up"), dm = section("damping"), st = section("stance"),
                   sw = section("swing"), cmd = section("command"), sf = section("safety"), fl = section("files"),
                   tr = section("tracking");
  c.stand_up_time_s = r.number(su, "stand_up", "time", 0.05, 10);
  c.stand_up_kp = r.number(su, "stand_up", "kp", 0, 5000);
  c.stand_up_kd = r.number(su, "stand_up", "kd", 0, 500);
  c.damping_kd = r.number(dm, "damping", "kd", 0, 500);
  c.stance_kd = r.number(st, "stance", "kd", 0, 500);
  c.swing_kp = r.number(sw, "swing", "kp", 0, 5000);
  c.swing_kd = r.number(sw, "swing", "kd", 0, 500);
  c.swing_height_m = r.number(sw, "swing", "height", 0.0, 1.0);
  c.swing_omega = r.number(sw, "swing", "omega", 0.0, 500.0);
  c.swing_zeta = r.number(sw, "swing", "zeta", 0.0, 10.0);
  c.seek_speed_mps = r.number(sw, "swing", "seek_speed", 0.0, 10.0);
  c.seek_depth_m = r.number(sw, "swing", "seek_depth", 0.0, 1.0);
  c.tracking.kp_p = r.vec<3>(tr, "tracking", "kp_position", 0.0, 1e4);
  c.tracking.kd_v = r.vec<3>(tr, "tracking", "kd_velocity", 0.0, 1e3);
  c.tracking.kp_theta = r.vec<3>(tr, "tracking", "kp_orientation", 0.0, 1e4);
  c.tracking.kd_rate = r.vec<3>(tr, "tracking", "kd_rate", 0.0, 1e3);
  c.tracking.max_correction_N = r.number(tr, "tracking", "max_correction", 0.0, 1e4);
  c.max_accel_mps2 = r.number(cmd, "command", "max_accel", 0.01, 100);
  c.max_yaw_accel_rps2 = r.number(cmd, "command", "max_yaw_accel", 0.01, 100);
  c.max_speed_mps = r.number(cmd, "command", "max_speed", 0.0, 20);
  c.max_yaw_rate_rps = r.number(cmd, "command", "max_yaw_rate", 0.0, 20);
  c.hold_radius_m = r.number(cmd, "command", "hold_radius", 0.0, 10.0);
  c.hold_leak_s = r.number(cmd, "command", "hold_leak", 0.0, 1000.0);
  c.hold_max_speed_mps = r.number(cmd, "command", "hold_max_speed", 0.0, 100.0);
  c.leg_timeout_s = r.number(sf, "safety", "leg_timeout", 0.001, 1.0);
  c.max_tilt_rad = r.number(sf, "safety", "max_tilt", 0.1, 3.2);
  for (auto [key, dst] : {std::pair<const char*, std::string*>{"rpc", &c.rpc_config}, {"heuristics", &c.heuristics}}) {
    const YAML::Node n = r.child(fl, "files", key);
    if (!n.IsScalar() || n.Scalar().empty()) r.fail(std::string("files.") + key, "a file path");
    *dst = n.Scalar();
  }
  return c;
}

ControllerConfig load_controller_config(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ModelError(path + ": cannot open controller file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_controller_config(ss.str(), path);
}

}  // namespace cheetah::control
