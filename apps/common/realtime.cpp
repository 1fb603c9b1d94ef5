#include "apps/common/realtime.h"

#include <cerrno>
#include <cstring>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <stdexcept>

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

std::string set_normal_priority() {
    sched_param param{};
    const int err = pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
    return err == 0 ? "normal priority (SCHED_OTHER)" : std::string("SCHED_OTHER refused: ") + std::strerror(err);
}

namespace {

// The CPUs the process was started with (before any pin_thread of this process), for an empty list.
const cpu_set_t& starting_mask() {
    static const cpu_set_t mask = [] {
        cpu_set_t m;
        CPU_ZERO(&m);
        if (sched_getaffinity(0, sizeof m, &m) != 0) {
            for (int c = 0; c < CPU_SETSIZE; ++c) CPU_SET(c, &m);
        }
        return m;
    }();
    return mask;
}

long parse_cpu(const std::string& text, const std::string& list) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 5)
        throw std::invalid_argument("CPU list '" + list + "': '" + text + "' is not a CPU number");
    const long c = std::stol(text);
    if (c >= CPU_SETSIZE) throw std::invalid_argument("CPU list '" + list + "': CPU " + text + " is out of range");
    return c;
}

}  // namespace

cpu_set_t parse_cpu_list(const std::string& list) {
    cpu_set_t set;
    CPU_ZERO(&set);
    size_t start = 0;
    while (start < list.size()) {
        size_t end = list.find(',', start);
        if (end == std::string::npos) end = list.size();
        const std::string part = list.substr(start, end - start);
        const size_t dash = part.find('-');
        const long lo = parse_cpu(part.substr(0, dash), list);
        const long hi = dash == std::string::npos ? lo : parse_cpu(part.substr(dash + 1), list);
        if (hi < lo) throw std::invalid_argument("CPU list '" + list + "': range '" + part + "' runs backwards");
        for (long c = lo; c <= hi; ++c) CPU_SET(static_cast<int>(c), &set);
        start = end + 1;
        if (end + 1 == list.size()) throw std::invalid_argument("CPU list '" + list + "' ends with a comma");
    }
    return set;
}

std::string pin_thread(const std::string& cpus) {
    const cpu_set_t& start = starting_mask();  // taken before this process pins anything
    const cpu_set_t set = cpus.empty() ? start : parse_cpu_list(cpus);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (cpus.empty()) return err == 0 ? "any CPU" : std::string("CPU mask not restored: ") + std::strerror(err);
    if (err != 0)
        return "CPU" + std::string(CPU_COUNT(&set) > 1 ? "s " : " ") + cpus + " refused (" + std::strerror(err) +
               (err == EINVAL ? ": no such CPU online" : "") + "); the thread stays where it was";
    return "CPU" + std::string(CPU_COUNT(&set) > 1 ? "s " : " ") + cpus;
}

}  // namespace apps
}  // namespace cheetah
