#include "apps/operator/command_sources.h"

#include <stdexcept>
#include <unistd.h>

namespace cheetah {
namespace operator_app {

bool ScriptSource::update(double t_s, OperatorCommand* cmd) {
    *cmd = script_.command_at(t_s);
    return t_s < script_.duration_s();
}

std::string ScriptSource::describe() const {
    return "script " + path_ + " (" + std::to_string(script_.entries().size()) + " entries, " +
           std::to_string(script_.duration_s()).substr(0, 5) + " s)";
}

bool KeyboardSource::update(double, OperatorCommand* cmd) {
    unsigned char buf[64];
    const int n = terminal_.read_available(buf, sizeof(buf));
    if (n < 0) throw std::runtime_error("the terminal closed");
    for (int i = 0; i < n; ++i) {
        const int key = decoder_.feed(buf[i]);
        if (key != kKeyNone && apply_key(key, config_, cmd) == KeyEffect::quit) return false;
    }
    return true;
}

bool GamepadSource::update(double, OperatorCommand* cmd) {
    js_event events[32];
    const int n = device_.read_events(events, 32);
    if (n < 0) throw std::runtime_error("gamepad " + path_ + " disconnected");
    for (int i = 0; i < n; ++i) {
        if (mapper_.apply(events[i], cmd) == KeyEffect::quit) return false;
    }
    return true;
}

bool GamepadSource::interactive() const { return isatty(STDOUT_FILENO) != 0; }

}  // namespace operator_app
}  // namespace cheetah
