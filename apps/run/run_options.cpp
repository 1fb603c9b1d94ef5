#include "apps/run/run_options.h"

#include <sstream>
#include <stdexcept>

#include "apps/common/cli_args.h"
#include "rpc/rpc_config.h"
#include "sim_ode/scenario.h"

namespace cheetah::run {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(s);
  while (std::getline(is, cur, sep)) out.push_back(cur);
  return out;
}

double number_field(const std::string& text, const std::string& flag) {
  const auto v = apps::parse_finite_double(text);
  if (!v) throw apps::CliError(flag + ": '" + text + "' is not a finite number");
  return *v;
}

// A repeatable flag's value: "--flag V" (advancing *i) or "--flag=V".  False when argv[*i] is another flag.
bool repeatable_value(const char* flag, const char* shape, int argc, const char* const* argv, int* i,
                      std::string* v) {
  const std::string a = argv[*i], f = flag;
  if (a == f) {
    if (*i + 1 >= argc) throw apps::CliError(f + ": expected " + shape);
    *v = argv[++*i];
    return true;
  }
  if (a.rfind(f + "=", 0) != 0) return false;
  *v = a.substr(f.size() + 1);
  return true;
}

}  // namespace

std::string run_usage() {
  return "usage: cheetah-run [options]\n"
         "  --robot NAME           config/robots/NAME.yaml, or a path ending in .yaml (default mini_cheetah)\n"
         "  --gait NAME            stand, amble, walking_trot, trot, running_trot, pace, bound, rotary_gallop\n"
         "                         or pronk (default trot)\n"
         "  --vx M_S               forward velocity command after the start [m/s] (default 0)\n"
         "  --vy M_S               lateral velocity command [m/s] (default 0)\n"
         "  --yaw-rate RAD_S       turn-rate command [rad/s] (default 0)\n"
         "  --timeline T:VX:VY:WZ,...  velocity commands from T s after the start on (replaces --vx/--vy/--yaw-rate)\n"
         "  --gait-at T:GAIT       switch to GAIT T s after the start (repeatable)\n"
         "  --duration S           simulated time [s] (default 5)\n"
         "  --start S              stand-up and settle before locomotion starts [s] (default 1.5)\n"
         "  --terrain NAME         config/scenarios/NAME.yaml (default flat)\n"
         "  --scenario FILE        an explicit scenario file (overrides --terrain)\n"
         "  --push T:NS:AZ_DEG     push the trunk at T s with NS N s towards AZ_DEG (0 forward, 90 left; repeatable)\n"
         "  --hit T:LEG:NS:AZ_DEG  hit LEG's shank (FR, FL, BR, BL) at its centre of mass at T s with NS N s,\n"
         "                         horizontally towards AZ_DEG in the body frame (a mallet hit; repeatable)\n"
         "  --drop M               start M m above the standing height (default 0)\n"
         "  --model-scale K        the controller's body length and width relative to the robot's (default 1)\n"
         "  --rpc-latency-ms X     plans apply X ms after their request (default: each solve's measured time)\n"
         "  --rpc-rate-hz F        at most F RPC requests per simulated second (default 100, the thesis' robot\n"
         "                         replanned at ~120 Hz trotting; 0: no limit, a new request as each plan arrives)\n"
         "  --rpc-solve-model BASE_MS:PER_ITER_MS  a solve takes BASE_MS + iterations x PER_ITER_MS (instead of its\n"
         "                         measured CPU time): latencies that do not depend on the host's load, for sweeps\n"
         "  --rpc-max-solve-ms X   drop plans that apply more than X ms after their request (default: the RPC\n"
         "                         file's solver.max_solve_time, 50 ms; a plan exactly that late is kept)\n"
         "  --rpc-spike-ms X:N     solve-time spikes (thesis 6.4): every N-th solve applies X ms after its request\n"
         "                         (the delay compensation still predicts the usual latency)\n"
         "  --no-plan-tracking     no feedback on the plan's trajectory between solutions (tracking off)\n"
         "  --seed N               sensor-noise seed (default 1)\n"
         "  --ideal-actuators      torques applied as commanded (no motor model)\n"
         "  --controller FILE      controller file (default config/controller/<robot>.yaml)\n"
         "  --body-height M        commanded body height [m] (default: the robot's nominal)\n"
         "  --heuristics LIST      the locomotion heuristics on (thesis Table 4.1, App. C): none, all or NAME[,NAME...]\n"
         "                         of translational_stepping, in_place_turning, high_speed_turning, capture_point,\n"
         "                         orientation_compensation, periodic_orientation, height_compensation (default: the\n"
         "                         heuristics file's `enabled` list, all when it has none); none = the thesis' base\n"
         "                         case (4.20): feet under the hips, level body at the commanded height\n"
         "  --gait-period MODE     adapt: the period follows the speed (thesis 2.27, the controller file's gait:\n"
         "                         block); fixed: the gait's own period (default: the file's period_adaptation)\n"
         "  --heuristics-file FILE  the heuristic parameters from FILE (config/heuristics/FILE.yaml, or a path\n"
         "                         ending in .yaml) instead of the controller file's `files.heuristics`; its robot\n"
         "                         must be the run's (an extracted file: scripts/extract.py --write-heuristics)\n"
         "  --adapt LIST           the model-parameter learning laws on (thesis 4.33-4.34): none or NAME[,NAME] of\n"
         "                         pitch (orientation compensation's pitch a1, a0 against a level body) and stepping\n"
         "                         (translational stepping a1, a0 in x, y against the landing error); default: the\n"
         "                         controller file's adaptation.enabled (none in the shipped files).  --json reports\n"
         "                         the learned values (\"adapted\"), the truth pitch error from the first full gait\n"
         "                         cycle on (pitch_error_mean_rad, _std_rad) and the mean landing error against the\n"
         "                         footstep calculated without the learned shift (step_error_mean_m), adapting or not\n"
         "  --weight NAME=A,B,C    replace the RPC file's weight block NAME (Q_p, Q_theta, Q_pdot, Q_thetadot,\n"
         "                         R_foot, R_force: x, y, z or roll, pitch, yaw; each in [0, 1e8]; repeatable)\n"
         "  --trace FILE.csv       write a per-step CSV trace (for plots)\n"
         "  --plan-trace FILE.jsonl  write every arriving RPC plan, one JSON object per line\n"
         "  --record-io FILE       write every tick's controller inputs and joint commands (%.17g text; the C API\n"
         "                         replay test reads it)\n"
         "  --json                 print the metrics as one JSON object\n"
         "  -h, --help             print this help and exit\n"
         "Exit 0 when the run finished, 3 when the robot fell, 1 on an error, 2 on bad usage.\n";
}

RunOptions parse_run_options(int argc, const char* const* argv) {
  // --push and --gait-at may repeat: collect those first, the rest goes through CliArgs.
  std::vector<const char*> rest;
  RunOptions o;
  for (int i = 0; i < argc; ++i) {
    std::string v;
    if (repeatable_value("--gait-at", "T:GAIT", argc, argv, &i, &v)) {
      const auto f = split(v, ':');
      if (f.size() != 2 || f[1].empty()) throw apps::CliError("--gait-at: expected T:GAIT, got '" + v + "'");
      const double t = number_field(f[0], "--gait-at");
      if (t < 0) throw apps::CliError("--gait-at: time must be >= 0");
      o.gait_steps.push_back({t, f[1]});
      continue;
    }
    if (repeatable_value("--push", "T:NS:AZ_DEG", argc, argv, &i, &v)) {
      const auto f = split(v, ':');
      if (f.size() != 3) throw apps::CliError("--push: expected T:NS:AZ_DEG, got '" + v + "'");
      Push p{number_field(f[0], "--push"), number_field(f[1], "--push"), number_field(f[2], "--push")};
      if (p.t_s < 0 || p.impulse_Ns < 0 || p.impulse_Ns > 200)
        throw apps::CliError("--push: time must be >= 0 and impulse in [0, 200] N s");
      o.pushes.push_back(p);
      continue;
    }
    if (repeatable_value("--hit", "T:LEG:NS:AZ_DEG", argc, argv, &i, &v)) {
      const auto f = split(v, ':');
      if (f.size() != 4) throw apps::CliError("--hit: expected T:LEG:NS:AZ_DEG, got '" + v + "'");
      Push p{number_field(f[0], "--hit"), number_field(f[2], "--hit"), number_field(f[3], "--hit"),
             sim::leg_index_from_name(f[1])};
      if (p.leg < 0) throw apps::CliError("--hit: leg '" + f[1] + "' is not one of FR, FL, BR, BL");
      if (p.t_s < 0 || p.impulse_Ns < 0 || p.impulse_Ns > 20)
        throw apps::CliError("--hit: time must be >= 0 and impulse in [0, 20] N s");
      o.pushes.push_back(p);
      continue;
    }
    if (repeatable_value("--weight", "NAME=A,B,C", argc, argv, &i, &v)) {
      const auto eq = v.find('=');
      const auto f = eq == std::string::npos ? std::vector<std::string>{} : split(v.substr(eq + 1), ',');
      if (eq == std::string::npos || eq == 0 || f.size() != 3)
        throw apps::CliError("--weight: expected NAME=A,B,C (e.g. Q_thetadot=100,100,50), got '" + v + "'");
      WeightOverride w;
      w.name = v.substr(0, eq);
      for (int j = 0; j < 3; ++j) w.v[j] = number_field(f[j], "--weight");
      try {  // the name and the range as the RPC file's loader checks them
        rpc::RpcWeights probe;
        rpc::set_rpc_weight(&probe, w.name, Eigen::Vector3d(w.v[0], w.v[1], w.v[2]));
      } catch (const std::exception& e) {
        throw apps::CliError(std::string("--weight: ") + e.what());
      }
      o.weights.push_back(w);
      continue;
    }
    rest.push_back(argv[i]);
  }
  apps::CliArgs args(static_cast<int>(rest.size()), rest.data());
  if (auto v = args.value("--robot")) o.robot = *v;
  if (auto v = args.value("--gait")) o.gait = *v;
  if (auto v = args.value("--terrain")) o.terrain = *v;
  if (auto v = args.value("--scenario")) o.scenario = *v;
  if (auto v = args.value("--controller")) o.controller_config = *v;
  if (auto v = args.value("--trace")) o.trace = *v;
  if (auto v = args.value("--plan-trace")) o.plan_trace = *v;
  if (auto v = args.value("--record-io")) o.record_io = *v;
  o.vx = args.number("--vx", 0.0, -5.0, 5.0);
  o.vy = args.number("--vy", 0.0, -5.0, 5.0);
  o.yaw_rate = args.number("--yaw-rate", 0.0, -6.0, 6.0);
  o.duration_s = args.number("--duration", 5.0, 0.01, 3600.0);
  o.start_s = args.number("--start", 1.5, 0.0, 60.0);
  o.drop_m = args.number("--drop", 0.0, 0.0, 5.0);
  o.model_scale = args.number("--model-scale", 1.0, 0.01, 10.0);
  o.rpc_latency_ms = args.number("--rpc-latency-ms", -1.0, -1.0, 10000.0);
  o.rpc_rate_hz = args.number("--rpc-rate-hz", kDefaultRpcRateHz, 0.0, 1000.0);
  o.rpc_max_solve_ms = args.number("--rpc-max-solve-ms", -1.0, -1.0, 10000.0);
  if (auto v = args.value("--rpc-spike-ms")) {
    const auto f = split(*v, ':');
    if (f.size() != 2) throw apps::CliError("--rpc-spike-ms: expected X:N, got '" + *v + "'");
    o.rpc_spike_ms = number_field(f[0], "--rpc-spike-ms");
    const double n = number_field(f[1], "--rpc-spike-ms");
    if (o.rpc_spike_ms < 0 || o.rpc_spike_ms > 10000 || n < 1 || n > 1e6 || n != static_cast<int>(n))
      throw apps::CliError("--rpc-spike-ms: X in [0, 10000] ms and N a whole number >= 1");
    o.rpc_spike_every = static_cast<int>(n);
  }
  o.plan_tracking = !args.flag("--no-plan-tracking");
  o.seed = args.integer("--seed", 1, 0, 1L << 40);
  if (auto v = args.value("--rpc-solve-model")) {
    const auto f = split(*v, ':');
    if (f.size() != 2) throw apps::CliError("--rpc-solve-model: expected BASE_MS:PER_ITER_MS, got '" + *v + "'");
    o.solve_model_base_ms = number_field(f[0], "--rpc-solve-model");
    o.solve_model_per_iter_ms = number_field(f[1], "--rpc-solve-model");
    if (o.solve_model_base_ms < 0 || o.solve_model_per_iter_ms < 0 || o.solve_model_base_ms > 1000 ||
        o.solve_model_per_iter_ms > 1000)
      throw apps::CliError("--rpc-solve-model: both times must be in [0, 1000] ms");
    if (o.rpc_latency_ms >= 0)
      throw apps::CliError("--rpc-solve-model and --rpc-latency-ms: give one (a forced latency has no solve time)");
  }
  o.body_height = args.number("--body-height", 0.0, 0.0, 2.0);
  if (auto v = args.value("--heuristics")) {
    try {
      o.heuristics = parse_heuristic_set(*v);
    } catch (const std::invalid_argument& e) {
      throw apps::CliError(std::string("--heuristics: ") + e.what());
    }
  }
  if (auto v = args.value("--gait-period")) {
    if (*v != "adapt" && *v != "fixed") throw apps::CliError("--gait-period: expected adapt or fixed, got '" + *v + "'");
    o.period_adaptation = *v == "adapt";
  }
  if (auto v = args.value("--heuristics-file")) {
    if (v->empty()) throw apps::CliError("--heuristics-file: expected a file name");
    o.heuristics_file = *v;
  }
  if (auto v = args.value("--adapt")) {
    control::AdaptationConfig a;
    try {
      control::parse_adaptation_list(*v, &a);
    } catch (const std::invalid_argument& e) {
      throw apps::CliError(std::string("--adapt: ") + e.what());
    }
    o.adapt = a;
  }
  o.ideal_actuators = args.flag("--ideal-actuators");
  o.json = args.flag("--json");
  if (auto v = args.value("--timeline")) {
    for (const auto& item : split(*v, ',')) {
      const auto f = split(item, ':');
      if (f.size() != 4) throw apps::CliError("--timeline: expected T:VX:VY:WZ items, got '" + item + "'");
      o.timeline.push_back({number_field(f[0], "--timeline"), number_field(f[1], "--timeline"),
                            number_field(f[2], "--timeline"), number_field(f[3], "--timeline")});
    }
  }
  args.finish();
  return o;
}

}  // namespace cheetah::run
