// Reading checked fields of the operator script: every error names the file, the line and the key.  Thin
// wrappers of the library's one config reader (config/config_reader.h) for ConfigError.
#pragma once

#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace cheetah {
namespace operator_app {

class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "file:line: key 'name': what" (line 1-based; omitted when the node has no position).
std::string field_error(const std::string& file, const YAML::Node& node, const std::string& key, const std::string& what);
// A finite number; NaN, infinity and text are refused.
double finite_number(const std::string& file, const YAML::Node& node, const std::string& key);
// Refuses keys of a map that are not in `allowed` (nullptr-terminated), naming the first stray key with the
// key path `parent` ("" for the top level).
void only_keys(const std::string& file, const YAML::Node& map, const char* const* allowed, const std::string& parent);

}  // namespace operator_app
}  // namespace cheetah
