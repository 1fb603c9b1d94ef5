#include "apps/operator/yaml_fields.h"

#include <cmath>
#include <cstring>

namespace cheetah {
namespace operator_app {

std::string field_error(const std::string& file, const YAML::Node& node, const std::string& key, const std::string& what) {
    std::string where = file;
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
    return where + ": key '" + key + "': " + what;
}

double finite_number(const std::string& file, const YAML::Node& node, const std::string& key) {
    if (!node.IsScalar()) throw ConfigError(field_error(file, node, key, "expected a number"));
    double v = 0.0;
    try {
        v = node.as<double>();
    } catch (const YAML::Exception&) {
        throw ConfigError(field_error(file, node, key, "'" + node.Scalar() + "' is not a number"));
    }
    if (std::isnan(v)) throw ConfigError(field_error(file, node, key, "NaN is not allowed"));
    if (!std::isfinite(v)) throw ConfigError(field_error(file, node, key, "infinite value is not allowed"));
    return v;
}

void only_keys(const std::string& file, const YAML::Node& map, const char* const* allowed, const std::string& where) {
    for (const auto& kv : map) {
        const std::string key = kv.first.as<std::string>();
        bool ok = false;
        for (const char* const* a = allowed; *a; ++a) ok = ok || key == *a;
        if (!ok) {
            std::string list;
            for (const char* const* a = allowed; *a; ++a) list += std::string(list.empty() ? "" : ", ") + *a;
            throw ConfigError(field_error(file, kv.first, key, "unknown key in " + where + " (allowed: " + list + ")"));
        }
    }
}

}  // namespace operator_app
}  // namespace cheetah
