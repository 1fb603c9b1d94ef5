// cheetah-sim: the ODE physics process (see sim_ode/sim_process.h), or a one-shot stand test / solver bench.
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "apps/common/cli_args.h"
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
    "  --lcm-url URL          LCM URL (default udpm://239.255.76.67:7667?ttl=0)\n"
    "  --plant-url URL        the motors' link, SIM_LEG_* and LEG_TORQUE_* (default: the --lcm-url)\n"
    "  --realtime             pace to the wall clock (default)\n"
    "  --lockstep             advance step k only when all four legs answered k\n"
    "  --lockstep-timeout-ms N  hold the last torques after N ms without an answer (default 100)\n"
    "  --truth-rate-hz F      SIM_TRUTH rate (default 100)\n"
    "  --duration S           stop after S s of simulated time (default: run until quit)\n"
    "  --stand-test [S]       hold the nominal stance in-process for S s (default 5), print JSON, exit\n"
    "  --bench                dWorldStep vs dWorldQuickStep (50, 20 iterations) real-time factors, print JSON lines, exit\n"
    "  -h, --help             print this help and exit\n";

int fail(const std::string& msg) {
  std::fprintf(stderr, "cheetah-sim: %s\n", msg.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cheetah;
  using namespace cheetah::sim;
  if (apps::help_requested(argc, argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  std::string robot_path, scenario_path;
  long seed = 1;
  double stand_s = 0, timeout_ms = 100;
  bool bench = false;
  SimOptions so;
  ProcessOptions po;
  try {
    apps::CliArgs args(argc, argv);
    robot_path = args.value("--robot").value_or("mini_cheetah");
    scenario_path = args.value("--scenario").value_or("flat");
    po.lcm_url = args.lcm_url();
    po.plant_url = args.plant_url(po.lcm_url);
    so.solver = args.choice("--solver", "dantzig", {"dantzig", "quickstep"}) == "quickstep" ? StepSolver::kQuickStep
                                                                                              : StepSolver::kDantzig;
    seed = args.integer("--seed", 1, 0, 9000000000000000L);
    so.dt_s = args.number("--dt", so.dt_s, 1e-5, 0.01);
    so.fixed_base = args.flag("--fixed-base");
    if (const auto mode = args.last_flag_of({"--realtime", "--lockstep"})) po.lockstep = *mode == "--lockstep";
    timeout_ms = args.number("--lockstep-timeout-ms", timeout_ms, 1, 60000);
    po.truth_rate_hz = args.number("--truth-rate-hz", po.truth_rate_hz, 0.1, 1e5);
    po.duration_s = args.number("--duration", po.duration_s, 0, 1e7);
    stand_s = args.optional_number("--stand-test", 5.0, 0.1, 1e4).value_or(0.0);
    bench = args.flag("--bench");
    args.finish();
  } catch (const apps::CliError& e) {
    return apps::usage_error("cheetah-sim", e.what(), kUsage);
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
