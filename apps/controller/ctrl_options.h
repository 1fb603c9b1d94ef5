// Command line of cheetah-ctrl -> NodeOptions.  Bad values throw apps::CliError naming the flag.
#pragma once

#include "apps/controller/controller_node.h"

namespace cheetah::ctrl_app {

extern const char* const kCtrlUsage;

NodeOptions parse_ctrl_options(int argc, const char* const* argv);

}  // namespace cheetah::ctrl_app
