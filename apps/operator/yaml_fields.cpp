// The operator script's field checks, on the library's one config reader (config/config_reader.h).
#include "apps/operator/yaml_fields.h"

#include "config/config_reader.h"

namespace cheetah {
namespace operator_app {

std::string field_error(const std::string& file, const YAML::Node& node, const std::string& key, const std::string& what) {
    return config::located(file, node, key, what);
}

double finite_number(const std::string& file, const YAML::Node& node, const std::string& key) {
    double v = 0.0;
    std::string why;
    if (!config::finite_number(node, &v, &why)) throw ConfigError(field_error(file, node, key, why));
    return v;
}

void only_keys(const std::string& file, const YAML::Node& map, const char* const* allowed, const std::string& where) {
    std::vector<std::string> keys;
    for (const char* const* a = allowed; *a; ++a) keys.emplace_back(*a);
    const std::string error = config::unknown_key_error(file, map, keys, where);
    if (!error.empty()) throw ConfigError(error);
}

}  // namespace operator_app
}  // namespace cheetah
