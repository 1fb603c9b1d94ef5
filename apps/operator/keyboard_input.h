// Keyboard control in a terminal.
//
//   w / s or up / down arrows   forward velocity up / down       (keyboard.vx_step)
//   a / d                       sideways velocity left / right   (keyboard.vy_step)
//   j / l or left / right       turn left / right                (keyboard.yaw_rate_step)
//   x                           zero all velocities
//   1 .. 9                      gait stand, amble, walking_trot, trot, running_trot, pace, bound,
//                               rotary_gallop, pronk, in locomotion mode
//   u  stand up      h  stand (zero velocities)      p  passive
//   space  e-stop (latched: damping)                 r  release the e-stop (to passive)
//   q  quit (a final stop-and-stand is sent)
//
// KeyDecoder turns terminal bytes (including arrow escape sequences) into key codes; apply_key() changes
// the command (pure, testable); RawTerminal switches stdin to unbuffered, no-echo input and restores it.
#pragma once

#include <termios.h>

#include "apps/operator/operator_config.h"

namespace cheetah {
namespace operator_app {

enum KeyCode : int { kKeyNone = 0, kKeyUp = 0x101, kKeyDown, kKeyLeft, kKeyRight };

class KeyDecoder {
public:
    // Feeds one byte; returns a key code (a printable byte, or kKey*) or kKeyNone while inside a sequence.
    int feed(unsigned char byte);

private:
    int state_ = 0;  // 0 normal, 1 after ESC, 2 after ESC [
};

enum class KeyEffect { none, changed, quit };

// Applies one key to the command; the result is already clamped to the configured ranges.
KeyEffect apply_key(int key, const OperatorConfig& config, OperatorCommand* cmd);

// The help text printed once above the status line.
const char* keyboard_help();

class RawTerminal {
public:
    // Throws std::runtime_error when stdin is not a terminal.
    RawTerminal();
    ~RawTerminal();
    RawTerminal(const RawTerminal&) = delete;
    RawTerminal& operator=(const RawTerminal&) = delete;
    // Reads the bytes available now (non-blocking) into `buf`; returns the count (0 when none), -1 on EOF.
    int read_available(unsigned char* buf, int size);

private:
    termios saved_{};
};

}  // namespace operator_app
}  // namespace cheetah
