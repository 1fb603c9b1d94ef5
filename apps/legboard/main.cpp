// cheetah-legboard: firmware-like leg boards on CAN, fed by the simulator over LCM.
//   cheetah-legboard --leg FR|FL|BR|BL|all --can socketcan:can0|udp:<bus> [options]   (kUsage, --help)
#include <cstdio>
#include <string>

#include "apps/common/cli_args.h"
#include "apps/common/stop_signals.h"
#include "apps/hw_bridge/actuator_cli.h"
#include "apps/legboard/legboard_node.h"

namespace {

const char* const kUsage =
    "usage: cheetah-legboard --leg FR|FL|BR|BL|all --can ADDR [options]\n"
    "  --leg NAME             the leg this board drives: FR, FL, BR, BL, or all four (one bus each)\n"
    "  --can ADDR             socketcan:<ifname>, udp:<bus>[@port], or udp:<bus>@HOST:PORT[/BIND[:BPORT]]\n"
    "                         (the host on another machine); with --leg all the first of four\n"
    "                         consecutive buses, or four addresses separated by commas\n"
    "  --robot FILE           robot parameter file (default config/robots/mini_cheetah.yaml)\n"
    "  --lcm-url URL|none     the simulator's LCM (default udpm://239.255.76.67:7667?ttl=0, optional;\n"
    "                         none: no simulator, the motors hold their state)\n"
    "  --plant-url URL        the simulator's link, SIM_LEG_* and LEG_TORQUE_*, when it is not the --lcm-url\n"
    "                         (which then carries only LEGBOARD_STATUS_*; default: the --lcm-url)\n"
    "  --firmware v1|v2       motor-controller firmware generation (default: the robot's actuator file, v2)\n"
    "  --reply-dlc 6|7        reply frame length (default: the generation's, 6 for v1, 7 for v2 with the\n"
    "                         voltage headroom byte)\n"
    "  --lockstep             answer each simulator step after the controller's commands for it\n"
    "  --lockstep-wait-ms N   with --lockstep: wait at most N ms for those commands (default 50)\n"
    "  -h, --help             print this help and exit\n"
    "Prints READY when running; SIGINT/SIGTERM stop it.\n";

cheetah::legboard_app::NodeOptions parse(int argc, char** argv) {
  using cheetah::apps::CliError;
  cheetah::apps::CliArgs args(argc, argv);
  cheetah::legboard_app::NodeOptions o;
  const auto leg = args.value("--leg");
  const auto can = args.value("--can");
  if (const auto r = args.value("--robot")) o.robot_file = *r;
  o.actuators = cheetah::hw::parse_actuator_options(args, true);
  // --lockstep: answer each simulator step after the controller's commands for it (see legboard_node.h).
  const bool lockstep = args.flag("--lockstep");
  const double wait_ms = args.number("--lockstep-wait-ms", 50.0, 1.0, 10000.0);
  if (lockstep) o.lockstep_wait_s = wait_ms * 1e-3;
  const auto url = args.value("--lcm-url");
  if (url && *url == "none") {
    o.lcm_url.clear();
  } else if (url) {
    const std::string problem = cheetah::apps::lcm_url_problem(*url);
    if (!problem.empty()) throw CliError("--lcm-url " + *url + ": " + problem);
    o.lcm_url = *url;
  } else {
    o.lcm_url = cheetah::apps::kDefaultLcmUrl;
    o.lcm_optional = true;
  }
  if (const auto plant = args.lcm_url_value("--plant-url")) {
    if (o.lcm_url.empty()) throw CliError("--plant-url needs an --lcm-url (not none)");
    o.plant_url = *plant;
  }
  args.finish();  // a stray argument first: it may be a misspelt --leg or --can
  if (!leg) throw CliError("--leg FR|FL|BR|BL|all is required");
  if (!can) throw CliError("--can socketcan:<ifname> | udp:<bus> is required");
  if (*leg == "all") {
    o.legs = {0, 1, 2, 3};
  } else {
    const int i = cheetah::hw::leg_index_from_name(*leg);
    if (i < 0) throw CliError("--leg " + *leg + ": expected FR, FL, BR, BL or all");
    o.legs = {i};
  }
  try {
    o.can = cheetah::legboard_app::expand_bus_addresses(*can, static_cast<int>(o.legs.size()));
  } catch (const std::exception& e) {
    throw CliError(e.what());
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (cheetah::apps::help_requested(argc, argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  try {
    cheetah::apps::StopSignals stop;
    const auto opt = parse(argc, argv);
    cheetah::legboard_app::Node node(opt);
    std::printf("READY %s\n", node.describe().c_str());
    std::fflush(stdout);
    return node.run(stop.fd());
  } catch (const cheetah::apps::CliError& e) {
    return cheetah::apps::usage_error("cheetah-legboard", e.what(), kUsage);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cheetah-legboard: %s\n", e.what());
    return 2;
  }
}
