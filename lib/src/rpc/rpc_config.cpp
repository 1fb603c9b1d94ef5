// RPC parameter files (config/rpc/*.yaml) over the one config reader.  Every key is required (the file is
// where the values live); the struct's initializers equal config/rpc/rpc.yaml (test/config checks it).
#include "rpc/rpc_config.h"

#include <cmath>
#include <string>

#include "config/config_reader.h"
#include "gait/gait_table.h"
#include "model/robot_model.h"

namespace cheetah::rpc {
namespace {

constexpr config::Raise kRaise = &config::raise_as<ModelError>;

// The 3 contiguous values of weight block `name`: Q is [p, Theta, pdot, Thetadot] (3.15), its blocks in order.
double* weight_block(RpcWeights* w, const std::string& name) {
  for (int b = 0; b < 4; ++b)
    if (name == kRpcWeightNames[b]) return w->Q.data() + 3 * b;
  if (name == "R_foot") return w->R_foot.data();
  if (name == "R_force") return w->R_force.data();
  throw ModelError("RPC weight '" + name + "': expected one of Q_p, Q_theta, Q_pdot, Q_thetadot, R_foot, R_force");
}

RpcConfig parse_document(const config::Document& doc) {
  const config::Map root = doc.root(
      {"horizon", "weights", "constraints", "solver", "delay_compensation", "solution_filter", "gait_switch"});
  RpcConfig c;
  const config::Map h = root.map("horizon", {"dt_nominal", "num_segments", "velocity_tau", "velocity_deadband"});
  c.dt_nominal_s = h.number("dt_nominal", 1e-3, 1.0);
  c.num_segments = h.integer("num_segments", 1, 100);
  c.velocity_tau_s = h.number("velocity_tau", 0.0, 10.0);
  c.velocity_deadband_mps = h.number("velocity_deadband", 0.0, 10.0);

  const config::Map w = root.map("weights", {"Q_p", "Q_theta", "Q_pdot", "Q_thetadot", "R_foot", "R_force"});  // kRpcWeightNames
  for (const char* name : kRpcWeightNames) set_rpc_weight(&c.weights, name, w.vec<3>(name, 0.0, kMaxRpcWeight));

  const config::Map k = root.map("constraints", {"mu", "f_z_min", "f_z_max", "tan_beta", "p_z_min", "p_z_max"});
  c.mu = k.number("mu", 0.01, 5.0);
  c.f_z_min = k.number("f_z_min", 0.0, 1e4);
  c.f_z_max = k.number("f_z_max", 0.0, 1e5);
  if (c.f_z_max <= c.f_z_min) k.fail("f_z_max", "expected a value above constraints.f_z_min");
  c.tan_beta = k.number("tan_beta", 0.01, 10.0);
  c.p_z_min = k.number("p_z_min", 0.0, 10.0);
  c.p_z_max = k.number("p_z_max", 0.0, 10.0);
  if (c.p_z_max <= c.p_z_min) k.fail("p_z_max", "expected a value above constraints.p_z_min");

  const config::Map s =
      root.map("solver", {"max_iterations", "max_cpu_time", "max_solve_time", "tol", "linear_solver"});
  c.max_iterations = s.integer("max_iterations", 1, 100000);
  c.max_cpu_time_s = s.number("max_cpu_time", 1e-4, 100.0);
  c.max_solve_time_s = s.number("max_solve_time", 1e-4, 100.0);
  c.tol = s.number("tol", 1e-12, 1.0);
  c.linear_solver = s.text("linear_solver");
  if (c.linear_solver != "ldl" && c.linear_solver != "mumps") s.fail("linear_solver", "expected ldl or mumps");

  const config::Map d = root.map("delay_compensation", {"filter_alpha", "initial_solve_time"});
  c.solve_time_filter_alpha = d.number("filter_alpha", 1e-6, 1.0);
  c.solve_time_initial_s = d.number("initial_solve_time", 0.0, 1.0);

  const config::Map f = root.map("solution_filter", {"force_tau", "footstep_tau"});
  c.force_smoothing_tau_s = f.number("force_tau", 0.0, 10.0);
  c.footstep_smoothing_tau_s = f.number("footstep_tau", 0.0, 10.0);

  const config::Map g = root.map("gait_switch", {"trigger_speed", "trigger_tilt", "settle_speed", "settle_tilt",
                                                 "settle_time", "recovery_gait", "recovery_period"});
  c.step_trigger_speed_mps = g.number("trigger_speed", 0.0, 100.0);
  c.step_trigger_tilt_rad = g.number("trigger_tilt", 0.0, 3.2);
  c.settle_speed_mps = g.number("settle_speed", 0.0, 100.0);
  c.settle_tilt_rad = g.number("settle_tilt", 0.0, 3.2);
  c.settle_time_s = g.number("settle_time", 0.0, 100.0);
  if (c.settle_speed_mps >= c.step_trigger_speed_mps)
    g.fail("settle_speed", "expected a value below gait_switch.trigger_speed (hysteresis)");
  if (c.settle_tilt_rad >= c.step_trigger_tilt_rad)
    g.fail("settle_tilt", "expected a value below gait_switch.trigger_tilt (hysteresis)");
  c.recovery_gait = g.text("recovery_gait");
  const GaitDef* gd = find_gait(c.recovery_gait);
  if (!gd || gd->is_static()) g.fail("recovery_gait", "expected the name of a stepping gait of Table 6.1");
  c.recovery_period_s = g.number("recovery_period", 0.0, 10.0);
  if (c.recovery_period_s > 0.0 && c.recovery_period_s < 0.1)
    g.fail("recovery_period", "expected 0 (the gait's own period) or a period of at least 0.1 s");
  return c;
}

}  // namespace

const std::array<const char*, 6> kRpcWeightNames = {"Q_p", "Q_theta", "Q_pdot", "Q_thetadot", "R_foot", "R_force"};

Eigen::Vector3d rpc_weight(const RpcWeights& w, const std::string& name) {
  RpcWeights copy = w;
  return Eigen::Map<const Eigen::Vector3d>(weight_block(&copy, name));
}

void set_rpc_weight(RpcWeights* w, const std::string& name, const Eigen::Vector3d& v) {
  double* block = weight_block(w, name);  // the name first: an unknown one is the clearer error
  for (int j = 0; j < 3; ++j)
    if (!std::isfinite(v[j]) || v[j] < 0.0 || v[j] > kMaxRpcWeight)
      throw ModelError("RPC weight '" + name + "': each value must be finite and in [0, 1e8], got " +
                       std::to_string(v[j]));
  Eigen::Map<Eigen::Vector3d> dst(block);
  dst = v;
}

RpcWeights shipped_rpc_weights() {
  RpcWeights w;
  w.Q << 1.0e2, 1.0e2, 5.0e3, 1.0e4, 3.0e3, 5.0e2, 1.0e3, 1.0e3, 1.0e2, 1.0e2, 1.0e2, 5.0e1;
  w.R_foot = Eigen::Vector3d(5.0e2, 5.0e2, 0.0);
  w.R_force = Eigen::Vector3d::Constant(3.0e-2);
  return w;
}

RpcConfig load_rpc_config(const std::string& path) { return parse_document(config::Document::load(path, kRaise)); }
RpcConfig parse_rpc_config(const std::string& yaml_text, const std::string& origin) {
  return parse_document(config::Document::parse(yaml_text, origin, kRaise));
}

}  // namespace cheetah::rpc
