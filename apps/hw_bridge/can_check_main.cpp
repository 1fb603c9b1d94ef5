// cheetah-can-check: conformance check of the three motors on one CAN bus.
//   cheetah-can-check --can socketcan:vcan0|udp:<bus> [options]   (kUsage, --help)
// Prints PASS/FAIL lines; exits 0 when every check passed, 1 when one failed, 2 on bad usage.
#include <cstdio>

#include "config/data_files.h"
#include "apps/common/cli_args.h"
#include "apps/hw_bridge/actuator_cli.h"
#include "apps/hw_bridge/can_check.h"
#include "model/robot_model.h"

namespace {

const char* const kUsage =
    "usage: cheetah-can-check --can ADDR [options]\n"
    "  --can ADDR             the bus to check: socketcan:<ifname> (e.g. socketcan:vcan0) or udp:<bus>\n"
    "  --firmware v1|v2       motor-controller firmware generation (default: the robot's actuator file, v2)\n"
    "  --reply-dlc 6|7        expected reply frame length (default: the generation's, 6 for v1, 7 for v2)\n"
    "  --robot FILE           robot parameter file; its actuator file gives the ranges and torque limits\n"
    "                         (default config/robots/mini_cheetah.yaml)\n"
    "  --torque-limit joint_limits|current_limit  where the motors clamp their torque (default: the actuator\n"
    "                         file's emulator.torque_limit; a real motor: current_limit, I_MAX KT GR)\n"
    "  --leg NAME             which leg's motors: FR, FL, BR or BL (default FR)\n"
    "  --timeout-ms N         wait at most N ms for each reply (default 200)\n"
    "  --sweep N              commands per motor in the sweep (default 12)\n"
    "  --gentle N_M           the check for motors on a robot, legs in the air: every command asks at most\n"
    "                         N_M N m at the actuator near the present position, nothing saturates, and the\n"
    "                         law is checked on the state each reply reports (default: the full check, which\n"
    "                         drives the torque limit and needs still shafts: an emulator or a clamped motor)\n"
    "  --log FILE             write every frame sent and received as a candump log\n"
    "  -h, --help             print this help and exit\n"
    "Prints PASS/FAIL lines; exits 0 when every check passed, 1 when one failed, 2 on bad usage.\n";

}  // namespace

int main(int argc, char** argv) {
  using cheetah::apps::CliError;
  if (cheetah::apps::help_requested(argc, argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  cheetah::hw::CanCheckOptions opt;
  std::string address, log_path;
  try {
    cheetah::apps::CliArgs args(argc, argv);
    const auto can = args.value("--can");
    const cheetah::hw::ActuatorOptions overrides = cheetah::hw::parse_actuator_options(args, true);
    const auto limit = args.value("--torque-limit");
    if (limit && *limit != "joint_limits" && *limit != "current_limit")
      throw CliError("--torque-limit " + *limit + ": expected joint_limits or current_limit");
    opt.timeout_ms = static_cast<int>(args.integer("--timeout-ms", opt.timeout_ms, 1, 60000));
    opt.sweep_per_motor = static_cast<int>(args.integer("--sweep", opt.sweep_per_motor, 1, 10000));
    opt.gentle_torque_Nm = args.number("--gentle", 0.0, 0.1, 18.0);
    log_path = args.value("--log").value_or("");
    const std::string robot = cheetah::config::find_data_file("robots", args.value("--robot").value_or("mini_cheetah"));
    const std::string leg_name = args.value("--leg").value_or("FR");
    const int leg = cheetah::hw::leg_index_from_name(leg_name);
    if (leg < 0) throw CliError("--leg " + leg_name + ": expected FR, FL, BR or BL");
    args.finish();  // a stray argument first: it may be a misspelt --can
    if (!can) throw CliError("--can socketcan:<ifname> | udp:<bus> is required");
    address = *can;
    cheetah::RobotModel model;
    try {
      model = cheetah::load_robot_model(robot);
    } catch (const std::exception& e) {
      throw CliError("--robot: " + std::string(e.what()));
    }
    cheetah::hw::ActuatorConfig actuators;
    try {
      actuators = cheetah::hw::load_actuator_config(model, overrides);
    } catch (const std::exception& e) {
      throw CliError("--robot: " + std::string(e.what()));
    }
    if (limit)
      actuators.board_torque_limit = *limit == "joint_limits" ? cheetah::hw::BoardTorqueLimit::kJointLimits
                                                              : cheetah::hw::BoardTorqueLimit::kCurrentLimit;
    const legboard_params p = cheetah::hw::legboard_params_for_leg(model.legs.at(leg), leg, actuators);
    opt.reply_dlc = actuators.reply_dlc;
    for (int j = 0; j < 3; ++j) {
      opt.ranges[j] = p.motor[j].ranges;
      opt.torque_limit_frame[j] = p.motor[j].tau_max_joint_Nm / p.motor[j].output_ratio;
    }
  } catch (const CliError& e) {
    return cheetah::apps::usage_error("cheetah-can-check", e.what(), kUsage);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cheetah-can-check: %s\n", e.what());
    return 2;
  }
  can_transport* bus = nullptr;
  char err[256];
  if (can_transport_open(address.c_str(), nullptr, &bus, err, sizeof err) != 0) {
    std::fprintf(stderr, "cheetah-can-check: %s\n", err);
    return 2;
  }
  if (!log_path.empty()) {
    opt.log = std::fopen(log_path.c_str(), "w");
    if (!opt.log) {
      std::fprintf(stderr, "cheetah-can-check: --log %s: cannot open for writing\n", log_path.c_str());
      can_transport_close(bus);
      return 2;
    }
    const size_t colon = address.find(':');
    opt.log_interface = address.substr(colon + 1, address.find('@') == std::string::npos ? std::string::npos
                                                                                          : address.find('@') - colon - 1);
  }
  const int failed = cheetah::hw::run_can_check(bus, opt, stdout);
  can_transport_close(bus);
  if (opt.log) std::fclose(opt.log);
  return failed == 0 ? 0 : 1;
}
