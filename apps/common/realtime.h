// Asking for real-time scheduling, and saying plainly when it is not granted.
//
// `try_realtime(priority)` switches the *calling thread* to SCHED_FIFO at `priority` (1..99) and, when
// `lock_memory`, locks the process's pages (mlockall) so page faults do not hit the loop.  Without root,
// CAP_SYS_NICE or an rtprio limit the kernel says EPERM: the loop then runs at normal priority, and the
// result's `note` is one line for the log explaining that and how to allow it.  Call it once from the loop
// thread before the loop starts (it allocates the note).
#pragma once

#include <string>

namespace cheetah {
namespace apps {

struct RealtimeResult {
    bool fifo = false;           // SCHED_FIFO granted
    bool memory_locked = false;  // mlockall succeeded (only tried when asked)
    std::string note;            // one line describing what was granted or refused
};

RealtimeResult try_realtime(int priority, bool lock_memory);

}  // namespace apps
}  // namespace cheetah
