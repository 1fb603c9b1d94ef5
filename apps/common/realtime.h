// Asking for real-time scheduling and CPU placement, and saying plainly when it is not granted.
//
// `try_realtime(priority)` switches the *calling thread* to SCHED_FIFO at `priority` (1..99) and, when
// `lock_memory`, locks the process's pages (mlockall) so page faults do not hit the loop.  Without root,
// CAP_SYS_NICE or an rtprio limit the kernel says EPERM: the loop then runs at normal priority, and the
// result's `note` is one line for the log explaining that and how to allow it.  Call it once from the loop
// thread before the loop starts (it allocates the note).
//
// `set_normal_priority()` puts the calling thread back to SCHED_OTHER (always permitted).  `pin_thread(cpus)`
// restricts the calling thread to a CPU list ("1", "0,1", "0-1"; empty: every CPU of the process's starting
// mask); a CPU that does not exist is reported in the note and the thread stays where it was.  Threads
// created afterwards inherit both the policy and the CPU mask, which is how a process places a worker
// thread: set, create the worker, set again for itself.
#pragma once

#include <sched.h>

#include <string>

namespace cheetah {
namespace apps {

struct RealtimeResult {
    bool fifo = false;           // SCHED_FIFO granted
    bool memory_locked = false;  // mlockall succeeded (only tried when asked)
    std::string note;            // one line describing what was granted or refused
};

RealtimeResult try_realtime(int priority, bool lock_memory);
// SCHED_OTHER for the calling thread; returns the note ("normal priority" or why not).
std::string set_normal_priority();

// A CPU list as taskset and /sys write it: comma-separated CPU numbers and ranges a-b (0..CPU_SETSIZE-1).
// Throws std::invalid_argument naming the bad part.  An empty list is the empty set.
cpu_set_t parse_cpu_list(const std::string& list);
// Restricts the calling thread to `cpus` (see above).  Returns one line: "CPU 1", "CPUs 0-1" or the refusal.
std::string pin_thread(const std::string& cpus);

}  // namespace apps
}  // namespace cheetah
