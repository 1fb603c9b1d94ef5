#include "apps/operator/keyboard_input.h"

#include <cerrno>
#include <stdexcept>
#include <unistd.h>

namespace cheetah {
namespace operator_app {

int KeyDecoder::feed(unsigned char byte) {
    switch (state_) {
        case 1:
            if (byte == '[') {
                state_ = 2;
                return kKeyNone;
            }
            state_ = 0;
            return byte;
        case 2:
            state_ = 0;
            switch (byte) {
                case 'A': return kKeyUp;
                case 'B': return kKeyDown;
                case 'C': return kKeyRight;
                case 'D': return kKeyLeft;
                default: return kKeyNone;
            }
        default:
            if (byte == 0x1b) {
                state_ = 1;
                return kKeyNone;
            }
            return byte;
    }
}

KeyEffect apply_key(int key, const OperatorConfig& config, OperatorCommand* cmd) {
    const KeyboardSteps& step = config.keyboard;
    switch (key) {
        case 'w': case 'W': case kKeyUp: cmd->vx_mps += step.vx_mps; break;
        case 's': case 'S': case kKeyDown: cmd->vx_mps -= step.vx_mps; break;
        case 'a': case 'A': cmd->vy_mps += step.vy_mps; break;
        case 'd': case 'D': cmd->vy_mps -= step.vy_mps; break;
        case 'j': case 'J': case kKeyLeft: cmd->yaw_rate_radps += step.yaw_rate_radps; break;
        case 'l': case 'L': case kKeyRight: cmd->yaw_rate_radps -= step.yaw_rate_radps; break;
        case 'x': case 'X': cmd->vx_mps = cmd->vy_mps = cmd->yaw_rate_radps = 0.0; break;
        case 'u': case 'U': if (!cmd->estop) cmd->mode = Mode::stand_up; break;
        case 'h': case 'H':
            if (!cmd->estop) {
                *cmd = stop_and_stand(*cmd);
                cmd->mode = Mode::stand;
            }
            break;
        case 'p': case 'P': if (!cmd->estop) cmd->mode = Mode::passive; break;
        case ' ':
            cmd->estop = true;
            cmd->mode = Mode::damping;
            cmd->vx_mps = cmd->vy_mps = cmd->yaw_rate_radps = 0.0;
            break;
        case 'r': case 'R':
            if (cmd->estop) {
                cmd->estop = false;
                cmd->mode = Mode::passive;
            }
            break;
        case 'q': case 'Q': return KeyEffect::quit;
        default:
            if (key >= '1' && key <= '9') {
                cmd->gait = kGaitNames[key - '1'];
                if (!cmd->estop) cmd->mode = Mode::locomotion;
                break;
            }
            return KeyEffect::none;
    }
    bool clamped = false;
    clamp_command(config, cmd, &clamped);
    return KeyEffect::changed;
}

const char* keyboard_help() {
    return "keys: w/s or up/down: forward  a/d: sideways  j/l or left/right: turn  x: zero velocity\n"
           "      1 stand 2 amble 3 walking_trot 4 trot 5 running_trot 6 pace 7 bound 8 rotary_gallop 9 pronk\n"
           "      u: stand up  h: stand  p: passive  space: E-STOP  r: release e-stop  q: quit";
}

RawTerminal::RawTerminal() {
    if (!isatty(STDIN_FILENO)) throw std::runtime_error("--keyboard needs a terminal on stdin");
    if (tcgetattr(STDIN_FILENO, &saved_) != 0) throw std::runtime_error("cannot read the terminal settings");
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);  // ISIG stays: Ctrl-C still stops the app
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    if (tcsetattr(STDIN_FILENO, TCSANOW, &raw) != 0) throw std::runtime_error("cannot set the terminal to raw input");
}

RawTerminal::~RawTerminal() { tcsetattr(STDIN_FILENO, TCSANOW, &saved_); }

int RawTerminal::read_available(unsigned char* buf, int size) {
    const ssize_t n = read(STDIN_FILENO, buf, static_cast<size_t>(size));
    if (n > 0) return static_cast<int>(n);
    if (n == 0) return 0;  // VMIN = 0: nothing typed
    return errno == EAGAIN || errno == EINTR ? 0 : -1;
}

}  // namespace operator_app
}  // namespace cheetah
