// The command-line overrides of the actuator file, parsed alike by every program that takes them:
//   --firmware v1|v2   the generation (its published velocity range where the file sets none, its reply length)
//   --reply-dlc 6|7    the reply length (default: the generation's, 6 for v1, 7 for v2)
#pragma once

#include <string>

#include "apps/common/cli_args.h"
#include "apps/hw_bridge/actuator_config.h"

namespace cheetah::hw {

inline ActuatorOptions parse_actuator_options(apps::CliArgs& args, bool with_reply_dlc) {
  ActuatorOptions o;
  if (const auto fw = args.value("--firmware")) {
    mc_firmware f;
    if (mc_firmware_parse(fw->c_str(), &f) != 0) throw apps::CliError("--firmware " + *fw + ": expected v1 or v2");
    o.firmware = f;
  }
  if (!with_reply_dlc) return o;
  if (const auto dlc = args.value("--reply-dlc")) {
    if (*dlc != "6" && *dlc != "7") throw apps::CliError("--reply-dlc " + *dlc + ": expected 6 or 7");
    o.reply_dlc = *dlc == "6" ? MC_REPLY_DLC : MC_REPLY_DLC_EXT;
  }
  return o;
}

}  // namespace cheetah::hw
