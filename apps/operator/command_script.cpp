#include "apps/operator/command_script.h"

#include <algorithm>

#include "apps/operator/yaml_fields.h"

namespace cheetah {
namespace operator_app {

namespace {

// Linear ramp of one numeric field: from `from` at t0 to `to` at t1.
struct Ramp {
    double from = 0.0, to = 0.0, t0 = 0.0, t1 = 0.0;
    double at(double t) const {
        if (t1 <= t0 || t >= t1) return to;
        if (t <= t0) return from;
        return from + (to - from) * (t - t0) / (t1 - t0);
    }
    void retarget(double t_now, double target, double ramp_s) {
        from = at(t_now);
        to = target;
        t0 = t_now;
        t1 = t_now + ramp_s;
    }
};

// A name given as a plain scalar (a map or a list there is refused, not converted).
std::string name_field(const std::string& file, const YAML::Node& node, const char* key) {
    if (!node.IsScalar()) throw ConfigError(field_error(file, node, key, "expected a name"));
    return node.Scalar();
}

ScriptEntry parse_entry(const std::string& file, const YAML::Node& node, double previous_t) {
    if (!node.IsMap()) throw ConfigError(field_error(file, node, "timeline", "each entry must be a map with t: ..."));
    static const char* const kKeys[] = {"t", "ramp", "vx", "vy", "yaw_rate", "body_height", "gait", "mode", "estop", nullptr};
    only_keys(file, node, kKeys, "");
    ScriptEntry e;
    e.line = node.Mark().line + 1;
    if (!node["t"]) throw ConfigError(field_error(file, node, "t", "every timeline entry needs a time"));
    e.t_s = finite_number(file, node["t"], "t");
    if (e.t_s < 0.0) throw ConfigError(field_error(file, node["t"], "t", "time must be >= 0"));
    if (e.t_s < previous_t) throw ConfigError(field_error(file, node["t"], "t", "times must not decrease"));
    if (node["ramp"]) {
        e.ramp_s = finite_number(file, node["ramp"], "ramp");
        if (e.ramp_s < 0.0) throw ConfigError(field_error(file, node["ramp"], "ramp", "ramp must be >= 0"));
    }
    if (node["vx"]) e.vx_mps = finite_number(file, node["vx"], "vx");
    if (node["vy"]) e.vy_mps = finite_number(file, node["vy"], "vy");
    if (node["yaw_rate"]) e.yaw_rate_radps = finite_number(file, node["yaw_rate"], "yaw_rate");
    if (node["body_height"]) {
        e.body_height_m = finite_number(file, node["body_height"], "body_height");
        if (*e.body_height_m < 0.0) throw ConfigError(field_error(file, node["body_height"], "body_height", "must be >= 0 (0 = nominal)"));
    }
    if (node["gait"]) {
        const std::string g = name_field(file, node["gait"], "gait");
        if (gait_index(g) < 0) {
            throw ConfigError(field_error(file, node["gait"], "gait",
                                          "unknown gait '" + g + "' (stand, amble, walking_trot, trot, running_trot, pace, "
                                          "bound, rotary_gallop, pronk)"));
        }
        e.gait = g;
    }
    if (node["mode"]) {
        Mode m;
        const std::string name = name_field(file, node["mode"], "mode");
        if (!parse_mode(name, &m)) {
            throw ConfigError(field_error(file, node["mode"], "mode",
                                          "unknown mode '" + name + "' (passive, stand_up, stand, locomotion, damping)"));
        }
        e.mode = m;
    }
    if (node["estop"]) {
        bool b = false;
        if (!node["estop"].IsScalar() || !YAML::convert<bool>::decode(node["estop"], b)) {
            throw ConfigError(field_error(file, node["estop"], "estop", "expected true or false"));
        }
        e.estop = b;
    }
    return e;
}

}  // namespace

CommandScript CommandScript::load_file(const std::string& path) {
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
        throw ConfigError(path + ": cannot open the script");
    } catch (const YAML::Exception& e) {
        throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
    }
    return from_node(&root, path);
}

CommandScript CommandScript::parse(const std::string& yaml_text, const std::string& name) {
    YAML::Node root;
    try {
        root = YAML::Load(yaml_text);
    } catch (const YAML::Exception& e) {
        throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
    }
    return from_node(&root, name);
}

CommandScript CommandScript::from_node(const void* root_node, const std::string& file) {
    const YAML::Node& root = *static_cast<const YAML::Node*>(root_node);
    if (!root.IsMap()) throw ConfigError(file + ": expected a map with a 'timeline' list");
    static const char* const kTop[] = {"timeline", "duration", "description", nullptr};
    only_keys(file, root, kTop, "");
    const YAML::Node timeline = root["timeline"];
    if (!timeline || !timeline.IsSequence() || timeline.size() == 0) {
        throw ConfigError(field_error(file, timeline ? timeline : root, "timeline", "needs a non-empty list of entries"));
    }
    CommandScript s;
    double previous_t = 0.0, end_s = 0.0;
    for (const auto& node : timeline) {
        ScriptEntry e = parse_entry(file, node, previous_t);
        previous_t = e.t_s;
        end_s = std::max(end_s, e.t_s + e.ramp_s);
        s.entries_.push_back(e);
    }
    s.duration_s_ = end_s;
    if (root["duration"]) {
        const double d = finite_number(file, root["duration"], "duration");
        if (d < previous_t) {
            throw ConfigError(field_error(file, root["duration"], "duration", "ends before the last timeline entry"));
        }
        s.duration_s_ = d;
    }
    return s;
}

OperatorCommand CommandScript::command_at(double t_s) const {
    OperatorCommand c;
    Ramp vx{c.vx_mps, c.vx_mps, 0, 0}, vy{c.vy_mps, c.vy_mps, 0, 0};
    Ramp yaw{c.yaw_rate_radps, c.yaw_rate_radps, 0, 0}, height{c.body_height_m, c.body_height_m, 0, 0};
    for (const ScriptEntry& e : entries_) {
        if (e.t_s > t_s) break;
        if (e.vx_mps) vx.retarget(e.t_s, *e.vx_mps, e.ramp_s);
        if (e.vy_mps) vy.retarget(e.t_s, *e.vy_mps, e.ramp_s);
        if (e.yaw_rate_radps) yaw.retarget(e.t_s, *e.yaw_rate_radps, e.ramp_s);
        if (e.body_height_m) height.retarget(e.t_s, *e.body_height_m, e.ramp_s);
        if (e.gait) c.gait = *e.gait;
        if (e.mode) c.mode = *e.mode;
        if (e.estop) c.estop = *e.estop;
    }
    c.vx_mps = vx.at(t_s);
    c.vy_mps = vy.at(t_s);
    c.yaw_rate_radps = yaw.at(t_s);
    c.body_height_m = height.at(t_s);
    return c;
}

}  // namespace operator_app
}  // namespace cheetah
