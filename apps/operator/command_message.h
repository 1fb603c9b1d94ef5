// Turns the app's command into the OPERATOR_CMD message, numbering messages 0, 1, 2, ... so the
// controller can see drops and restarts.
#pragma once

#include <cstdint>

#include "apps/operator/operator_command.h"
#include "cheetah/operator_command_t.hpp"

namespace cheetah {
namespace operator_app {

inline constexpr const char* kOperatorChannel = "OPERATOR_CMD";

class CommandMessageBuilder {
public:
    // The message for `cmd` (which must already be clamped), stamped `utime_us`; each call takes the next seq.
    operator_command_t build(const OperatorCommand& cmd, int64_t utime_us);
    int64_t next_seq() const { return next_seq_; }

private:
    int64_t next_seq_ = 0;
};

}  // namespace operator_app
}  // namespace cheetah
