#include "apps/operator/operator_config.h"

#include <cmath>
#include <optional>
#include <utility>

#include "apps/operator/yaml_fields.h"
#include "config/config_reader.h"

namespace cheetah {
namespace operator_app {

namespace {

constexpr config::Raise kRaise = &config::raise_as<ConfigError>;

Range read_range(const config::Map& parent, const std::string& key, Range fallback) {
    const std::optional<config::Map> m = parent.optional_map(key, {"min", "max"});
    if (!m) return fallback;
    constexpr double inf = HUGE_VAL;
    Range r = fallback;
    r.min = m->number("min", -inf, inf, r.min);
    r.max = m->number("max", -inf, inf, r.max);
    if (r.min > r.max) parent.fail(key, "min is above max");
    return r;
}

OperatorConfig parse_document(const config::Document& doc) {
    OperatorConfig c;
    if (doc.empty()) return c;
    const config::Map root = doc.root({"vx", "vy", "yaw_rate", "body_height", "publish_rate_hz", "keyboard", "gamepad"});
    c.vx_mps = read_range(root, "vx", c.vx_mps);
    c.vy_mps = read_range(root, "vy", c.vy_mps);
    c.yaw_rate_radps = read_range(root, "yaw_rate", c.yaw_rate_radps);
    c.body_height_m = read_range(root, "body_height", c.body_height_m);
    if (c.body_height_m.min < 0.0) root.map("body_height", {"min", "max"}).fail("min", "must be >= 0");
    c.publish_rate_hz = root.number("publish_rate_hz", 1.0, 1000.0, c.publish_rate_hz);
    constexpr double inf = HUGE_VAL;
    if (const auto k = root.optional_map("keyboard", {"vx_step", "vy_step", "yaw_rate_step"})) {
        c.keyboard.vx_mps = k->number("vx_step", -inf, inf, c.keyboard.vx_mps);
        c.keyboard.vy_mps = k->number("vy_step", -inf, inf, c.keyboard.vy_mps);
        c.keyboard.yaw_rate_radps = k->number("yaw_rate_step", -inf, inf, c.keyboard.yaw_rate_radps);
    }
    if (const auto g = root.optional_map("gamepad", {"axis_vx", "axis_vy", "axis_yaw", "deadband", "button_stand_up",
                                                     "button_estop", "button_stand", "button_locomotion",
                                                     "button_gait_prev", "button_gait_next", "button_quit",
                                                     "button_release_estop"})) {
        GamepadMap& m = c.gamepad;
        // An index 0..255, or -1 for none.
        for (auto [key, dst] : {std::pair<const char*, int*>{"axis_vx", &m.axis_vx}, {"axis_vy", &m.axis_vy},
                                {"axis_yaw", &m.axis_yaw}, {"button_stand_up", &m.button_stand_up},
                                {"button_estop", &m.button_estop}, {"button_stand", &m.button_stand},
                                {"button_locomotion", &m.button_locomotion}, {"button_gait_prev", &m.button_gait_prev},
                                {"button_gait_next", &m.button_gait_next}, {"button_quit", &m.button_quit},
                                {"button_release_estop", &m.button_release_estop}})
            *dst = g->integer(key, -1, 255, *dst);
        m.deadband = g->number("deadband", 0.0, 1.0, m.deadband);
        if (m.deadband >= 1.0) g->fail("deadband", "must be within [0, 1)");
    }
    return c;
}

}  // namespace

OperatorConfig load_operator_config(const std::string& path) {
    return parse_document(config::Document::load(path, kRaise));
}

OperatorConfig parse_operator_config(const std::string& yaml_text, const std::string& origin) {
    return parse_document(config::Document::parse(yaml_text, origin, kRaise));
}

std::string clamp_command(const OperatorConfig& config, OperatorCommand* cmd, bool* clamped) {
    if (!std::isfinite(cmd->vx_mps)) return "vx is not finite";
    if (!std::isfinite(cmd->vy_mps)) return "vy is not finite";
    if (!std::isfinite(cmd->yaw_rate_radps)) return "yaw_rate is not finite";
    if (!std::isfinite(cmd->body_height_m)) return "body_height is not finite";
    if (gait_index(cmd->gait) < 0) return "unknown gait '" + cmd->gait + "'";
    const OperatorCommand before = *cmd;
    cmd->vx_mps = config.vx_mps.clamp(cmd->vx_mps);
    cmd->vy_mps = config.vy_mps.clamp(cmd->vy_mps);
    cmd->yaw_rate_radps = config.yaw_rate_radps.clamp(cmd->yaw_rate_radps);
    // 0 keeps its meaning "nominal"; any other height is brought into range.
    if (cmd->body_height_m != 0.0) cmd->body_height_m = config.body_height_m.clamp(cmd->body_height_m);
    if (cmd->body_height_m < 0.0) cmd->body_height_m = 0.0;
    if (clamped) {
        *clamped = before.vx_mps != cmd->vx_mps || before.vy_mps != cmd->vy_mps ||
                   before.yaw_rate_radps != cmd->yaw_rate_radps || before.body_height_m != cmd->body_height_m;
    }
    return "";
}

}  // namespace operator_app
}  // namespace cheetah
