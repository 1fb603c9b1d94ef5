#include "apps/common/instance_lock.h"

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <functional>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

namespace cheetah {
namespace apps {

InstanceLock::InstanceLock(const std::string& program, const std::string& lcm_url) {
    // The URL is hashed so any URL fits the 107-byte socket name.
    char hash[17];
    std::snprintf(hash, sizeof(hash), "%016zx", std::hash<std::string>{}(lcm_url));
    name_ = "cheetah-rpc/" + program + "/" + hash;
    fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) {
        problem_ = std::string("cannot create the instance lock socket: ") + std::strerror(errno);
        return;
    }
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    // Abstract namespace: a leading NUL byte, then the name (not NUL-terminated).
    std::memcpy(addr.sun_path + 1, name_.data(), name_.size());
    const socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name_.size());
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len) != 0) {
        const int err = errno;
        close(fd_);
        fd_ = -1;
        problem_ = err == EADDRINUSE
                       ? program + " is already running on this host with LCM URL " + lcm_url + "; refusing to start a second one"
                       : std::string("cannot take the instance lock: ") + std::strerror(err);
    }
}

InstanceLock::~InstanceLock() {
    if (fd_ >= 0) close(fd_);
}

}  // namespace apps
}  // namespace cheetah
