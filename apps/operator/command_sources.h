// Where the operator's commands come from: a script, the keyboard or a gamepad.  The app's loop asks the
// source for the command once per publish period.
#pragma once

#include <memory>
#include <string>

#include "apps/operator/command_script.h"
#include "apps/operator/gamepad_input.h"
#include "apps/operator/keyboard_input.h"
#include "apps/operator/operator_config.h"

namespace cheetah {
namespace operator_app {

class CommandSource {
public:
    virtual ~CommandSource() = default;
    // Updates `cmd` for time `t_s` since the start.  Returns false when the source is finished (end of the
    // script, quit key or button).  Throws std::runtime_error when the input is lost (gamepad unplugged).
    virtual bool update(double t_s, OperatorCommand* cmd) = 0;
    // True when the source wants the status line drawn on the terminal.
    virtual bool interactive() const { return false; }
    virtual std::string describe() const = 0;
};

class ScriptSource final : public CommandSource {
public:
    explicit ScriptSource(CommandScript script, std::string path) : script_(std::move(script)), path_(std::move(path)) {}
    bool update(double t_s, OperatorCommand* cmd) override;
    std::string describe() const override;

private:
    CommandScript script_;
    std::string path_;
};

class KeyboardSource final : public CommandSource {
public:
    explicit KeyboardSource(const OperatorConfig& config) : config_(config) {}
    bool update(double t_s, OperatorCommand* cmd) override;
    bool interactive() const override { return true; }
    std::string describe() const override { return "keyboard"; }

private:
    const OperatorConfig& config_;
    RawTerminal terminal_;
    KeyDecoder decoder_;
};

class GamepadSource final : public CommandSource {
public:
    GamepadSource(const OperatorConfig& config, const std::string& path) : path_(path), mapper_(config), device_(path) {}
    bool update(double t_s, OperatorCommand* cmd) override;
    bool interactive() const override;
    std::string describe() const override { return "gamepad " + path_; }

private:
    std::string path_;
    GamepadMapper mapper_;
    JoystickDevice device_;
};

}  // namespace operator_app
}  // namespace cheetah
