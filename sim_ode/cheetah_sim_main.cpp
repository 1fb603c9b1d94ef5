// cheetah-sim: the ODE physics process (see sim_ode/sim_process.h), or a one-shot stand test / solver bench.
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "config/data_files.h"
#include "sim_ode/sim_process.h"
#include "sim_ode/stand_test.h"

namespace {

const char* const kUsage =
    "usage: cheetah-sim [options]\n"
    "  --robot NAME|FILE      robot parameter file (default mini_cheetah: config/robots/mini_cheetah.yaml)\n"
    "  --scenario NAME|FILE   scenario file (default flat: config/scenarios/flat.yaml)\n"
    "  --seed N               sensor-noise seed (default 1)\n"
    "  --dt S                 physics step [s] (default 0.001)\n"
    "  --solver NAME          dantzig (dWorldStep, default) or quickstep (dWorldQuickStep)\n"
    "  --fixed-base           weld the trunk in the air (leg tests)\n"
    "  --lcm-url URL          default udpm://239.255.76.67:7667?ttl=0\n"
    "  --realtime             pace to the wall clock (default)\n"
    "  --lockstep             advance step k only when all four legs answered k\n"
    "  --lockstep-timeout-ms N  hold the last torques after N ms without an answer (default 100)\n"
    "  --truth-rate-hz F      SIM_TRUTH rate (default 100)\n"
    "  --duration S           stop after S s of simulated time (default: run until quit)\n"
    "  --stand-test [S]       hold the nominal stance in-process for S s (default 5), print JSON, exit\n"
    "  --bench                dWorldStep vs dWorldQuickStep (50, 20 iterations) real-time factors, print JSON lines, exit\n";

int fail(const std::string& msg) {
  std::fprintf(stderr, "cheetah-sim: %s\n", msg.c_str());
  return 2;
}

bool parse_double(const char* s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(*out);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cheetah;
  using namespace cheetah::sim;
  std::string robot_path = "mini_cheetah", scenario_path = "flat";
  double seed = 1, stand_s = 0, timeout_ms = 100;
  bool bench = false;
  SimOptions so;
  ProcessOptions po;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)what;
      return argv[++i];
    };
    auto number = [&](double* out, double lo, double hi) {
      const char* v = value(a.c_str());
      return v && parse_double(v, out) && *out >= lo && *out <= hi;
    };
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (a == "--robot" || a == "--scenario" || a == "--lcm-url" || a == "--solver") {
      const char* v = value(a.c_str());
      if (!v) return fail(a + " needs a value");
      if (a == "--robot") robot_path = v;
      else if (a == "--scenario") scenario_path = v;
      else if (a == "--lcm-url") po.lcm_url = v;
      else if (std::string(v) == "dantzig") so.solver = StepSolver::kDantzig;
      else if (std::string(v) == "quickstep") so.solver = StepSolver::kQuickStep;
      else return fail("--solver must be dantzig or quickstep, got '" + std::string(v) + "'");
    } else if (a == "--seed") {
      if (!number(&seed, 0, 9e15)) return fail("--seed needs a non-negative integer");
    } else if (a == "--dt") {
      if (!number(&so.dt_s, 1e-5, 0.01)) return fail("--dt needs a step in [1e-5, 0.01] s");
    } else if (a == "--fixed-base") {
      so.fixed_base = true;
    } else if (a == "--realtime") {
      po.lockstep = false;
    } else if (a == "--lockstep") {
      po.lockstep = true;
    } else if (a == "--lockstep-timeout-ms") {
      if (!number(&timeout_ms, 1, 60000)) return fail("--lockstep-timeout-ms needs a value in [1, 60000]");
    } else if (a == "--truth-rate-hz") {
      if (!number(&po.truth_rate_hz, 0.1, 1e5)) return fail("--truth-rate-hz needs a value in [0.1, 1e5]");
    } else if (a == "--duration") {
      if (!number(&po.duration_s, 0, 1e7)) return fail("--duration needs a non-negative number of seconds");
    } else if (a == "--stand-test") {
      stand_s = 5.0;
      if (i + 1 < argc && argv[i + 1][0] != '-') {
        if (!number(&stand_s, 0.1, 1e4)) return fail("--stand-test takes a duration in [0.1, 1e4] s");
      }
    } else if (a == "--bench") {
      bench = true;
    } else {
      return fail("unknown option '" + a + "' (see --help)");
    }
  }
  po.lockstep_timeout_s = timeout_ms * 1e-3;

  try {
    const RobotModel model = load_robot_model(config::find_data_file("robots", robot_path));
    const Scenario scenario = load_scenario(config::find_data_file("scenarios", scenario_path));
    if (bench) {
      std::printf("%s", run_solver_bench(model, scenario, so.dt_s, 4.0).c_str());
      return 0;
    }
    if (stand_s > 0) {
      const StandTestResult r = run_stand_test(model, scenario, so, stand_s, static_cast<uint64_t>(seed));
      std::printf("%s\n", stand_test_json(r).c_str());
      if (!r.ok) std::fprintf(stderr, "cheetah-sim: stand test: %s\n", r.error.c_str());
      return r.ok ? 0 : 1;
    }
    // SIGINT/SIGTERM arrive on a descriptor the loop polls, so stopping is an ordinary clean exit.
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigprocmask(SIG_BLOCK, &stop, nullptr);
    const int stop_fd = signalfd(-1, &stop, SFD_CLOEXEC);
    if (stop_fd < 0) return fail("cannot create the signal descriptor");
    Simulator sim(model, scenario, static_cast<uint64_t>(seed), so);
    SimProcess proc(sim, po);
    const int rc = proc.run(stop_fd);
    std::printf("STATS %s\n", proc.stats_json().c_str());
    std::fflush(stdout);
    close(stop_fd);
    return rc;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
