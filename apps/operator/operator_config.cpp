#include "apps/operator/operator_config.h"

#include <cmath>

#include "apps/operator/yaml_fields.h"

namespace cheetah {
namespace operator_app {

namespace {

Range read_range(const std::string& file, const YAML::Node& parent, const std::string& key, Range fallback) {
    const YAML::Node node = parent[key];
    if (!node) return fallback;
    if (!node.IsMap()) throw ConfigError(field_error(file, node, key, "expected {min: .., max: ..}"));
    static const char* const kAllowed[] = {"min", "max", nullptr};
    only_keys(file, node, kAllowed, key);
    Range r = fallback;
    if (node["min"]) r.min = finite_number(file, node["min"], key + ".min");
    if (node["max"]) r.max = finite_number(file, node["max"], key + ".max");
    if (r.min > r.max) throw ConfigError(field_error(file, node, key, "min is above max"));
    return r;
}

int read_index(const std::string& file, const YAML::Node& parent, const std::string& key, int fallback) {
    const YAML::Node node = parent[key];
    if (!node) return fallback;
    const double v = finite_number(file, node, key);
    if (v != std::floor(v) || v < -1 || v > 255) {
        throw ConfigError(field_error(file, node, key, "expected an index 0..255 (or -1 for none)"));
    }
    return static_cast<int>(v);
}

}  // namespace

OperatorConfig load_operator_config(const std::string& path) {
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
        throw ConfigError(path + ": cannot open the operator configuration");
    } catch (const YAML::Exception& e) {
        throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
    }
    OperatorConfig c;
    if (!root || root.IsNull()) return c;
    if (!root.IsMap()) throw ConfigError(path + ": expected a map at the top level");
    static const char* const kTop[] = {"vx", "vy", "yaw_rate", "body_height", "publish_rate_hz", "keyboard", "gamepad", nullptr};
    only_keys(path, root, kTop, "the top level");
    c.vx_mps = read_range(path, root, "vx", c.vx_mps);
    c.vy_mps = read_range(path, root, "vy", c.vy_mps);
    c.yaw_rate_radps = read_range(path, root, "yaw_rate", c.yaw_rate_radps);
    c.body_height_m = read_range(path, root, "body_height", c.body_height_m);
    if (c.body_height_m.min < 0.0) throw ConfigError(field_error(path, root["body_height"], "body_height.min", "must be >= 0"));
    if (root["publish_rate_hz"]) {
        c.publish_rate_hz = finite_number(path, root["publish_rate_hz"], "publish_rate_hz");
        if (c.publish_rate_hz < 1.0 || c.publish_rate_hz > 1000.0) {
            throw ConfigError(field_error(path, root["publish_rate_hz"], "publish_rate_hz", "must be within [1, 1000]"));
        }
    }
    if (const YAML::Node k = root["keyboard"]) {
        static const char* const kKeys[] = {"vx_step", "vy_step", "yaw_rate_step", nullptr};
        only_keys(path, k, kKeys, "keyboard");
        if (k["vx_step"]) c.keyboard.vx_mps = finite_number(path, k["vx_step"], "keyboard.vx_step");
        if (k["vy_step"]) c.keyboard.vy_mps = finite_number(path, k["vy_step"], "keyboard.vy_step");
        if (k["yaw_rate_step"]) c.keyboard.yaw_rate_radps = finite_number(path, k["yaw_rate_step"], "keyboard.yaw_rate_step");
    }
    if (const YAML::Node g = root["gamepad"]) {
        static const char* const kKeys[] = {"axis_vx", "axis_vy", "axis_yaw", "deadband", "button_stand_up", "button_estop",
                                            "button_stand", "button_locomotion", "button_gait_prev", "button_gait_next",
                                            "button_quit", "button_release_estop", nullptr};
        only_keys(path, g, kKeys, "gamepad");
        GamepadMap& m = c.gamepad;
        m.axis_vx = read_index(path, g, "axis_vx", m.axis_vx);
        m.axis_vy = read_index(path, g, "axis_vy", m.axis_vy);
        m.axis_yaw = read_index(path, g, "axis_yaw", m.axis_yaw);
        if (g["deadband"]) {
            m.deadband = finite_number(path, g["deadband"], "gamepad.deadband");
            if (m.deadband < 0.0 || m.deadband >= 1.0) throw ConfigError(field_error(path, g["deadband"], "gamepad.deadband", "must be within [0, 1)"));
        }
        m.button_stand_up = read_index(path, g, "button_stand_up", m.button_stand_up);
        m.button_estop = read_index(path, g, "button_estop", m.button_estop);
        m.button_stand = read_index(path, g, "button_stand", m.button_stand);
        m.button_locomotion = read_index(path, g, "button_locomotion", m.button_locomotion);
        m.button_gait_prev = read_index(path, g, "button_gait_prev", m.button_gait_prev);
        m.button_gait_next = read_index(path, g, "button_gait_next", m.button_gait_next);
        m.button_quit = read_index(path, g, "button_quit", m.button_quit);
        m.button_release_estop = read_index(path, g, "button_release_estop", m.button_release_estop);
    }
    return c;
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
