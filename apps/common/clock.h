// Clocks of the processes.  Loops and timeouts use the monotonic clock (never jumps); message `utime` fields
// that are wall clock use the realtime clock.  Both are plain reads, safe in a 1 kHz path.
#pragma once

#include <cstdint>
#include <time.h>

namespace cheetah {
namespace apps {

inline int64_t monotonic_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// Wall clock in microseconds since the epoch (the `utime` of messages stamped by the operator).
inline int64_t wall_utime_us() {
    timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000LL + ts.tv_nsec / 1000;
}

}  // namespace apps
}  // namespace cheetah
