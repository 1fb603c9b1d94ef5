#include "rpc/rpc_config.h"

#include "gait/gait_table.h"
#include "heuristics/config_reader.h"

namespace cheetah::rpc {
namespace {

RpcConfig parse_node(const YAML::Node& root, const std::string& origin) {
  config::Reader r(origin);
  RpcConfig c;
  YAML::Node h = r.child(root, "", "horizon");
  c.dt_nominal_s = r.number(h, "horizon", "dt_nominal", 1e-3, 1.0);
  c.num_segments = r.integer(h, "horizon", "num_segments", 1, 100);
  c.velocity_tau_s = r.number(h, "horizon", "velocity_tau", 0.0, 10.0);
  c.velocity_deadband_mps = r.number(h, "horizon", "velocity_deadband", 0.0, 10.0);

  YAML::Node w = r.child(root, "", "weights");
  c.weights.Q.segment<3>(0) = r.vec<3>(w, "weights", "Q_p", 0.0, 1e8);
  c.weights.Q.segment<3>(3) = r.vec<3>(w, "weights", "Q_theta", 0.0, 1e8);
  c.weights.Q.segment<3>(6) = r.vec<3>(w, "weights", "Q_pdot", 0.0, 1e8);
  c.weights.Q.segment<3>(9) = r.vec<3>(w, "weights", "Q_thetadot", 0.0, 1e8);
  c.weights.R_foot = r.vec<3>(w, "weights", "R_foot", 0.0, 1e8);
  c.weights.R_force = r.vec<3>(w, "weights", "R_force", 0.0, 1e8);

  YAML::Node k = r.child(root, "", "constraints");
  c.mu = r.number(k, "constraints", "mu", 0.01, 5.0);
  c.f_z_min = r.number(k, "constraints", "f_z_min", 0.0, 1e4);
  c.f_z_max = r.number(k, "constraints", "f_z_max", 0.0, 1e5);
  if (c.f_z_max <= c.f_z_min) r.fail("constraints.f_z_max", "a value above constraints.f_z_min");
  c.tan_beta = r.number(k, "constraints", "tan_beta", 0.01, 10.0);
  c.p_z_min = r.number(k, "constraints", "p_z_min", 0.0, 10.0);
  c.p_z_max = r.number(k, "constraints", "p_z_max", 0.0, 10.0);
  if (c.p_z_max <= c.p_z_min) r.fail("constraints.p_z_max", "a value above constraints.p_z_min");

  YAML::Node s = r.child(root, "", "solver");
  c.max_iterations = r.integer(s, "solver", "max_iterations", 1, 100000);
  c.max_cpu_time_s = r.number(s, "solver", "max_cpu_time", 1e-4, 100.0);
  c.max_solve_time_s = r.number(s, "solver", "max_solve_time", 1e-4, 100.0);
  c.tol = r.number(s, "solver", "tol", 1e-12, 1.0);
  YAML::Node ls = r.child(s, "solver", "linear_solver");
  c.linear_solver = ls.IsScalar() ? ls.as<std::string>() : std::string();
  if (c.linear_solver != "ldl" && c.linear_solver != "mumps") r.fail("solver.linear_solver", "ldl or mumps");

  YAML::Node d = r.child(root, "", "delay_compensation");
  c.solve_time_filter_alpha = r.number(d, "delay_compensation", "filter_alpha", 1e-6, 1.0);
  c.solve_time_initial_s = r.number(d, "delay_compensation", "initial_solve_time", 0.0, 1.0);

  YAML::Node f = r.child(root, "", "solution_filter");
  c.force_smoothing_tau_s = r.number(f, "solution_filter", "force_tau", 0.0, 10.0);
  c.footstep_smoothing_tau_s = r.number(f, "solution_filter", "footstep_tau", 0.0, 10.0);

  YAML::Node g = r.child(root, "", "gait_switch");
  c.step_trigger_speed_mps = r.number(g, "gait_switch", "trigger_speed", 0.0, 100.0);
  c.step_trigger_tilt_rad = r.number(g, "gait_switch", "trigger_tilt", 0.0, 3.2);
  c.settle_speed_mps = r.number(g, "gait_switch", "settle_speed", 0.0, 100.0);
  c.settle_tilt_rad = r.number(g, "gait_switch", "settle_tilt", 0.0, 3.2);
  c.settle_time_s = r.number(g, "gait_switch", "settle_time", 0.0, 100.0);
  if (c.settle_speed_mps >= c.step_trigger_speed_mps)
    r.fail("gait_switch.settle_speed", "a value below gait_switch.trigger_speed (hysteresis)");
  if (c.settle_tilt_rad >= c.step_trigger_tilt_rad)
    r.fail("gait_switch.settle_tilt", "a value below gait_switch.trigger_tilt (hysteresis)");
  YAML::Node rg = r.child(g, "gait_switch", "recovery_gait");
  c.recovery_gait = rg.IsScalar() ? rg.as<std::string>() : std::string();
  const GaitDef* gd = find_gait(c.recovery_gait);
  if (!gd || gd->is_static()) r.fail("gait_switch.recovery_gait", "the name of a stepping gait of Table 6.1");
  c.recovery_period_s = r.number(g, "gait_switch", "recovery_period", 0.0, 10.0);
  if (c.recovery_period_s > 0.0 && c.recovery_period_s < 0.1)
    r.fail("gait_switch.recovery_period", "0 (the gait's own period) or a period of at least 0.1 s");
  return c;
}

}  // namespace

RpcConfig load_rpc_config(const std::string& path) { return parse_node(config::load_yaml_file(path), path); }
RpcConfig parse_rpc_config(const std::string& yaml_text, const std::string& origin) {
  return parse_node(config::load_yaml_text(yaml_text, origin), origin);
}

}  // namespace cheetah::rpc
