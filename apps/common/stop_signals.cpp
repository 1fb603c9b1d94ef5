#include "apps/common/stop_signals.h"

#include <cerrno>
#include <cstring>
#include <pthread.h>
#include <signal.h>
#include <stdexcept>
#include <string>
#include <sys/signalfd.h>
#include <unistd.h>

namespace cheetah {
namespace apps {

namespace {
sigset_t stop_signal_set() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    return set;
}
}  // namespace

StopSignals::StopSignals() {
    sigset_t set = stop_signal_set();
    if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) {
        throw std::runtime_error("cannot block SIGINT/SIGTERM");
    }
    fd_ = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd_ < 0) {
        throw std::runtime_error(std::string("signalfd failed: ") + std::strerror(errno));
    }
}

StopSignals::~StopSignals() {
    if (fd_ >= 0) close(fd_);
    // The mask stays blocked: a signal arriving during shutdown must not kill the process half-way.
}

bool StopSignals::requested() {
    if (requested_) return true;
    signalfd_siginfo info;
    const ssize_t n = read(fd_, &info, sizeof(info));
    if (n == static_cast<ssize_t>(sizeof(info))) {
        requested_ = true;
        signal_number_ = static_cast<int>(info.ssi_signo);
    }
    return requested_;
}

}  // namespace apps
}  // namespace cheetah
