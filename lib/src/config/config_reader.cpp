#include "config/config_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cheetah::config {

struct Document::State {
  std::string origin;
  std::string folder;
  Raise raise;
};

std::string located(const std::string& file, const YAML::Node& node, const std::string& key,
                    const std::string& what) {
  std::string where = file;
  if (node.IsDefined()) {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
  }
  return where + ": key '" + key + "': " + what;
}

bool finite_number(const YAML::Node& node, double* value, std::string* why) {
  if (!node.IsScalar()) {
    *why = "expected a number";
    return false;
  }
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    *why = "'" + node.Scalar() + "' is not a number";
    return false;
  }
  if (std::isnan(v)) {
    *why = "NaN is not allowed";
    return false;
  }
  if (!std::isfinite(v)) {
    *why = "infinite value is not allowed";
    return false;
  }
  *value = v;
  return true;
}

std::string unknown_key_error(const std::string& file, const YAML::Node& map, const std::vector<std::string>& keys,
                              const std::string& path) {
  for (const auto& kv : map) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<not a name>");
    bool known = false;
    for (const auto& a : keys) known = known || a == k;
    if (known) continue;
    std::string list;
    for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
    return located(file, kv.first, path.empty() ? k : path + "." + k, "unknown key (known: " + list + ")");
  }
  return "";
}

std::string parent_folder(const std::string& file) {
  const std::size_t slash = file.find_last_of('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : file.substr(0, slash);
}

std::string resolve_relative(const std::string& folder, const std::string& path) {
  if (folder.empty() || path.empty() || path[0] == '/') return path;
  return folder == "/" ? "/" + path : folder + "/" + path;
}

// ---- Document ----

Document Document::parse(const std::string& text, const std::string& origin, Raise raise) {
  auto s = std::make_shared<State>(State{origin, parent_folder(origin), raise});
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string where = origin;
    if (e.mark.line >= 0) where += ":" + std::to_string(e.mark.line + 1);
    raise(where + ": not valid YAML: " + e.msg);
    throw std::logic_error("config::Raise returned");
  }
  return Document(std::move(s), root);
}

Document Document::load(const std::string& path, Raise raise) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    raise(path + ": cannot open file");
    throw std::logic_error("config::Raise returned");
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), path, raise);
}

bool Document::empty() const { return !root_ || root_.IsNull(); }
const std::string& Document::origin() const { return state_->origin; }

Map Document::root(std::initializer_list<const char*> keys) const {
  if (!root_.IsMap()) {
    state_->raise(state_->origin + ": expected a YAML mapping at the top level");
    throw std::logic_error("config::Raise returned");
  }
  return Map(state_, root_, "", keys);
}

// ---- Map ----

Map::Map(std::shared_ptr<const Document::State> s, YAML::Node node, std::string path,
         std::initializer_list<const char*> keys)
    : state_(std::move(s)), node_(std::move(node)), path_(std::move(path)) {
  for (const char* k : keys) keys_.emplace_back(k);
  const std::string error = unknown_key_error(state_->origin, node_, keys_, path_);
  if (!error.empty()) {
    state_->raise(error);
    throw std::logic_error("config::Raise returned");
  }
}

std::string Map::path_of(const std::string& key) const {
  if (path_.empty()) return key;
  if (!key.empty() && key[0] == '[') return path_ + key;
  return path_ + "." + key;
}

void Map::fail_at(const YAML::Node& n, const std::string& full, const std::string& what) const {
  state_->raise(located(state_->origin, n, full, what));
  throw std::logic_error("config::Raise returned");
}

void Map::fail(const std::string& key, const std::string& what) const {
  const YAML::Node n = node_[key];
  fail_at(n ? n : node_, path_of(key), what);
}

YAML::Node Map::get(const std::string& key) const {
  bool declared = false;
  for (const auto& a : keys_) declared = declared || a == key;
  if (!declared) throw std::logic_error("config reader: key '" + path_of(key) + "' read but not declared");
  return node_[key];
}

bool Map::has(const std::string& key) const { return static_cast<bool>(get(key)); }

YAML::Node Map::node(const std::string& key) const { return get(key); }

double Map::checked(const YAML::Node& n, const std::string& full, double lo, double hi) const {
  double v = 0.0;
  std::string why;
  if (!finite_number(n, &v, &why)) fail_at(n, full, why);
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "expected a number in [" << lo << ", " << hi << "], got " << n.Scalar();
    fail_at(n, full, os.str());
  }
  return v;
}

double Map::number(const std::string& key, double lo, double hi) const {
  const YAML::Node n = get(key);
  if (!n) fail_at(node_, path_of(key), "missing (expected a number)");
  return checked(n, path_of(key), lo, hi);
}

double Map::number(const std::string& key, double lo, double hi, double fallback) const {
  const YAML::Node n = get(key);
  return n ? checked(n, path_of(key), lo, hi) : fallback;
}

int Map::integer(const std::string& key, int lo, int hi) const {
  const double v = number(key, lo, hi);
  if (v != std::floor(v)) fail(key, "expected an integer");
  return static_cast<int>(v);
}

int Map::integer(const std::string& key, int lo, int hi, int fallback) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

void Map::numbers(const std::string& key, int count, double lo, double hi, double* out,
                  const double* fallback) const {
  const YAML::Node n = get(key);
  const std::string full = path_of(key);
  if (!n) {
    if (!fallback) fail_at(node_, full, "missing (expected a list of " + std::to_string(count) + " numbers)");
    for (int i = 0; i < count; ++i) out[i] = fallback[i];
    return;
  }
  if (!n.IsSequence() || static_cast<int>(n.size()) != count)
    fail_at(n, full, "expected a list of " + std::to_string(count) + " numbers");
  for (int i = 0; i < count; ++i) out[i] = checked(n[i], full + "[" + std::to_string(i) + "]", lo, hi);
}

Eigen::Matrix3d Map::matrix3(const std::string& key) const {
  const YAML::Node n = get(key);
  const std::string full = path_of(key);
  const char* shape = "expected a 3x3 matrix as 3 rows of 3 numbers";
  if (!n) fail_at(node_, full, std::string("missing (") + shape + ")");
  if (!n.IsSequence() || n.size() != 3) fail_at(n, full, shape);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    if (!n[r].IsSequence() || n[r].size() != 3) fail_at(n[r], full, shape);
    for (int c = 0; c < 3; ++c)
      m(r, c) = checked(n[r][c], full + "[" + std::to_string(r) + "][" + std::to_string(c) + "]", -HUGE_VAL,
                        HUGE_VAL);
  }
  return m;
}

std::string Map::text(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n) fail_at(node_, path_of(key), "missing (expected a string)");
  if (!n.IsScalar() || n.Scalar().empty()) fail_at(n, path_of(key), "expected a non-empty string");
  return n.Scalar();
}

std::string Map::text(const std::string& key, const std::string& fallback) const {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  if (!n.IsScalar()) fail_at(n, path_of(key), "expected a string");
  return n.Scalar();
}

bool Map::flag(const std::string& key, bool fallback) const {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) fail_at(n, path_of(key), "expected true or false");
  return b;
}

std::string Map::file_path(const std::string& key) const {
  return resolve_relative(state_->folder, text(key));
}

Map Map::map(const std::string& key, std::initializer_list<const char*> keys) const {
  const YAML::Node n = get(key);
  if (!n) fail_at(node_, path_of(key), "missing (expected a mapping)");
  if (!n.IsMap()) fail_at(n, path_of(key), "expected a mapping");
  return Map(state_, n, path_of(key), keys);
}

std::optional<Map> Map::optional_map(const std::string& key, std::initializer_list<const char*> keys) const {
  if (!has(key)) return std::nullopt;
  return map(key, keys);
}

std::vector<Map> Map::map_list(const std::string& key, std::initializer_list<const char*> keys,
                               std::size_t min_size, std::size_t max_size) const {
  const YAML::Node n = get(key);
  const std::string full = path_of(key);
  std::ostringstream expected;
  expected << "a list of " << min_size << " to " << max_size << " entries";
  if (!n) {
    if (min_size == 0) return {};
    fail_at(node_, full, "missing (expected " + expected.str() + ")");
  }
  if (!n.IsSequence() || n.size() < min_size || n.size() > max_size) fail_at(n, full, "expected " + expected.str());
  std::vector<Map> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = full + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) fail_at(n[i], item, "expected a mapping");
    out.push_back(Map(state_, n[i], item, keys));
  }
  return out;
}

}  // namespace cheetah::config
