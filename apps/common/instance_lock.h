// One process of a kind per host and LCM network: `InstanceLock` binds an abstract-namespace Unix socket
// named after the program and the LCM URL.  The kernel releases it when the process exits, however it exits,
// so there are no stale lock files.  A second controller started by mistake on the same host and URL gets
// `acquired() == false` and should refuse to run with the holder's description.  (A second one on another
// machine is not seen here; the controller's status traffic is the place to notice that.)
//
//   InstanceLock lock("cheetah-ctrl", lcm_url);
//   if (!lock.acquired()) { fprintf(stderr, "%s\n", lock.problem().c_str()); return 1; }
#pragma once

#include <string>

namespace cheetah {
namespace apps {

class InstanceLock {
public:
    InstanceLock(const std::string& program, const std::string& lcm_url);
    ~InstanceLock();
    InstanceLock(const InstanceLock&) = delete;
    InstanceLock& operator=(const InstanceLock&) = delete;

    bool acquired() const { return fd_ >= 0; }
    // Why it was not acquired (empty when it was).
    const std::string& problem() const { return problem_; }
    // The abstract socket name used (for messages and tests).
    const std::string& name() const { return name_; }

private:
    int fd_ = -1;
    std::string name_;
    std::string problem_;
};

}  // namespace apps
}  // namespace cheetah
