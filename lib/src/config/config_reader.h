// The one reader of every YAML parameter file (robot, controller, RPC, heuristics, scenario, operator).
//
// Strict by construction: a section is opened with the list of keys it may hold, so a key that is not in the
// list is refused at once ("unknown key (known: ...)"), before a misspelt required key could be reported as
// missing.  Every error names the file, the line (yaml-cpp's Mark, 1-based) and the full key path:
//   config/controller/mini_cheetah.yaml:12: key 'swing.heigth': unknown key (known: kp, kd, height, ...)
// Errors are thrown through the caller's `Raise` function, so each loader keeps the exception type its callers
// catch (ModelError, ScenarioError, ...).
//
// Defaults: an optional value is read with a fallback, and the fallback passed is always the member's
// compiled-in value (the struct's initializer), so a default is defined in one place only.
//
// Paths inside a file (Map::file_path) are resolved relative to the folder of the file that names them.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cheetah::config {

// Throws the caller's exception with `message`; must not return.
using Raise = void (*)(const std::string& message);
template <class E>
[[noreturn]] void raise_as(const std::string& message) {
  throw E(message);
}

// "file:line: key 'path': what"; the line is omitted when the node carries none (built in code).
std::string located(const std::string& file, const YAML::Node& node, const std::string& key,
                    const std::string& what);
// A finite number from a scalar node.  On failure returns false and sets *why ("expected a number",
// "'x' is not a number", "NaN is not allowed", "infinite value is not allowed").
bool finite_number(const YAML::Node& node, double* value, std::string* why);
// The error for the first key of mapping `map` (at `path`, "" for the top level) that is not in `keys`:
// "file:line: key 'path.k': unknown key (known: a, b, ...)"; "" when every key is known.
std::string unknown_key_error(const std::string& file, const YAML::Node& map, const std::vector<std::string>& keys,
                              const std::string& path);
// Parent folder of a file path ("" when it has none), and `path` resolved against it (absolute paths and an
// empty folder leave it unchanged).
std::string parent_folder(const std::string& file);
std::string resolve_relative(const std::string& folder, const std::string& path);

class Map;

// One loaded YAML document.
class Document {
 public:
  // A missing file: "<path>: cannot open file"; bad YAML: "<path>:<line>: not valid YAML: <reason>".
  static Document load(const std::string& path, Raise raise);
  static Document parse(const std::string& text, const std::string& origin, Raise raise);

  // True for an empty document (no content at all).
  bool empty() const;
  // The top-level mapping with its allowed keys (not a mapping: an error).
  Map root(std::initializer_list<const char*> keys) const;
  const std::string& origin() const;

 private:
  struct State;
  Document(std::shared_ptr<const State> s, YAML::Node root) : state_(std::move(s)), root_(std::move(root)) {}
  std::shared_ptr<const State> state_;
  YAML::Node root_;
  friend class Map;
};

// A mapping in a document and the keys it may hold.  Reading a key outside that list is a programming error
// (std::logic_error).
class Map {
 public:
  // ---- presence ----
  bool has(const std::string& key) const;
  // ---- numbers (range checked, finite); the fallback versions are for optional keys ----
  double number(const std::string& key, double lo, double hi) const;
  double number(const std::string& key, double lo, double hi, double fallback) const;
  int integer(const std::string& key, int lo, int hi) const;
  int integer(const std::string& key, int lo, int hi, int fallback) const;
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const std::string& key, double lo, double hi) const {
    Eigen::Matrix<double, N, 1> v;
    numbers(key, N, lo, hi, v.data(), nullptr);
    return v;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const std::string& key, double lo, double hi,
                                  const Eigen::Matrix<double, N, 1>& fallback) const {
    Eigen::Matrix<double, N, 1> v;
    numbers(key, N, lo, hi, v.data(), fallback.data());
    return v;
  }
  // Three rows of three numbers.
  Eigen::Matrix3d matrix3(const std::string& key) const;
  // ---- text, flags, paths ----
  std::string text(const std::string& key) const;  // a non-empty string
  std::string text(const std::string& key, const std::string& fallback) const;
  bool flag(const std::string& key, bool fallback) const;
  // A file named in this file, resolved relative to this file's folder (absolute paths stay as they are).
  std::string file_path(const std::string& key) const;
  // ---- nested sections ----
  Map map(const std::string& key, std::initializer_list<const char*> keys) const;
  std::optional<Map> optional_map(const std::string& key, std::initializer_list<const char*> keys) const;
  // A list of mappings of `min_size` .. `max_size` entries (absent = empty when min_size is 0).
  std::vector<Map> map_list(const std::string& key, std::initializer_list<const char*> keys, std::size_t min_size,
                            std::size_t max_size) const;
  // The raw node of a key (null when absent), for values of their own shape; errors through fail().
  YAML::Node node(const std::string& key) const;

  // Throws "file:line: key 'path.key': what" at the key's node when present, else at this mapping.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // Full path of a key in this mapping ("swing.height", "legs[2].name").
  std::string path_of(const std::string& key) const;
  const std::string& path() const { return path_; }

 private:
  Map(std::shared_ptr<const Document::State> s, YAML::Node node, std::string path,
      std::initializer_list<const char*> keys);
  YAML::Node get(const std::string& key) const;  // checks the key is declared
  void numbers(const std::string& key, int n, double lo, double hi, double* out, const double* fallback) const;
  double checked(const YAML::Node& n, const std::string& full, double lo, double hi) const;
  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& full, const std::string& what) const;

  std::shared_ptr<const Document::State> state_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> keys_;
  friend class Document;
};

}  // namespace cheetah::config
