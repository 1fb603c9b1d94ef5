#include "apps/common/realtime.h"

#include <cerrno>
#include <cstring>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

namespace cheetah {
namespace apps {

RealtimeResult try_realtime(int priority, bool lock_memory) {
    RealtimeResult r;
    const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
    if (priority < lo || priority > hi) {
        r.note = "SCHED_FIFO priority " + std::to_string(priority) + " outside [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]; running at normal priority";
        return r;
    }
    sched_param param{};
    param.sched_priority = priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err == 0) {
        r.fifo = true;
        r.note = "SCHED_FIFO priority " + std::to_string(priority);
    } else if (err == EPERM) {
        r.note = "SCHED_FIFO not permitted (needs root, CAP_SYS_NICE or an rtprio limit in "
                 "/etc/security/limits.conf); running at normal priority, expect more jitter";
    } else {
        r.note = std::string("SCHED_FIFO refused: ") + std::strerror(err) + "; running at normal priority";
    }
    if (lock_memory) {
        if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
            r.memory_locked = true;
            r.note += ", memory locked";
        } else {
            r.note += std::string(", memory not locked (") + std::strerror(errno) + ")";
        }
    }
    return r;
}

}  // namespace apps
}  // namespace cheetah
