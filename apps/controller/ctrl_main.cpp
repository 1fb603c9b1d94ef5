// cheetah-ctrl: the locomotion controller as a process (see controller_node.h).
//   parse args -> instance locks -> create -> READY -> loop -> stop.
#include <cstdio>
#include <string>

#include "apps/common/cli_args.h"
#include "apps/common/instance_lock.h"
#include "apps/common/stop_signals.h"
#include "apps/controller/controller_node.h"
#include "apps/controller/ctrl_options.h"

int main(int argc, char** argv) {
  using namespace cheetah;
  if (apps::help_requested(argc, argv)) {
    std::fputs(ctrl_app::kCtrlUsage, stdout);
    return 0;
  }
  try {
    apps::StopSignals stop;  // first, so the solver thread inherits the blocked signals
    const ctrl_app::NodeOptions opt = ctrl_app::parse_ctrl_options(argc, argv);
    // A second controller on this host is refused: one per LCM URL and one per CAN bus.
    apps::InstanceLock lcm_lock("cheetah-ctrl", opt.lcm_url);
    if (!lcm_lock.acquired()) {
      std::fprintf(stderr, "cheetah-ctrl: %s\n", lcm_lock.problem().c_str());
      return 1;
    }
    std::vector<std::unique_ptr<apps::InstanceLock>> bus_locks;
    for (const std::string& bus : opt.can) {
      bus_locks.push_back(std::make_unique<apps::InstanceLock>("cheetah-ctrl-can", bus));
      if (!bus_locks.back()->acquired()) {
        std::fprintf(stderr, "cheetah-ctrl: another cheetah-ctrl on this host drives CAN bus %s; refusing to start a second one\n",
                     bus.c_str());
        return 1;
      }
    }
    ctrl_app::ControllerNode node(opt);
    std::printf("READY %s\n", node.describe().c_str());
    std::fflush(stdout);
    const int rc = node.run(stop.fd());
    std::printf("STATS %s\n", node.stats_json().c_str());
    std::fflush(stdout);
    return rc;
  } catch (const apps::CliError& e) {
    return apps::usage_error("cheetah-ctrl", e.what(), ctrl_app::kCtrlUsage);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cheetah-ctrl: %s\n", e.what());
    return 1;
  }
}
