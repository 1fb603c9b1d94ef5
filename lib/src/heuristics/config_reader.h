// A small YAML reader for parameter files: every missing or malformed key is a ModelError naming the file
// (origin), the full key and what was expected, so a user sees one clear line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <string>

#include "model/robot_model.h"

namespace cheetah::config {

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw ModelError(origin_ + ": key '" + key + "': expected " + expected);
  }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  YAML::Node child(const YAML::Node& parent, const std::string& pkey, const std::string& key) const {
    if (!parent.IsMap()) fail(pkey.empty() ? std::string("<root>") : pkey, "a mapping");
    YAML::Node n = parent[key];
    if (!n) fail(join(pkey, key), "a value (missing)");
    return n;
  }

  double number(const YAML::Node& parent, const std::string& pkey, const std::string& key, double lo,
                double hi) const {
    const std::string full = join(pkey, key);
    return scalar(child(parent, pkey, key), full, lo, hi);
  }

  int integer(const YAML::Node& parent, const std::string& pkey, const std::string& key, int lo, int hi) const {
    const std::string full = join(pkey, key);
    const double v = number(parent, pkey, key, lo, hi);
    if (v != std::floor(v)) fail(full, "an integer");
    return static_cast<int>(v);
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vec(const YAML::Node& parent, const std::string& pkey, const std::string& key,
                                  double lo, double hi) const {
    const std::string full = join(pkey, key);
    YAML::Node n = child(parent, pkey, key);
    if (!n.IsSequence() || static_cast<int>(n.size()) != N) fail(full, "a list of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = scalar(n[i], full + "[" + std::to_string(i) + "]", lo, hi);
    return v;
  }

  const std::string& origin() const { return origin_; }

 private:
  double scalar(const YAML::Node& n, const std::string& full, double lo, double hi) const {
    double v = 0.0;
    if (!n.IsScalar()) fail(full, "a number");
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(full, "a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "a finite number in [" << lo << ", " << hi << "], got " << n.Scalar();
      fail(full, os.str());
    }
    return v;
  }

  std::string origin_;
};

// Loads a file into a YAML node; a missing or unparsable file is a ModelError naming it.
inline YAML::Node load_yaml_file(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ModelError(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": malformed YAML: " + e.what());
  }
}
inline YAML::Node load_yaml_text(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ModelError(origin + ": malformed YAML: " + e.what());
  }
}

}  // namespace cheetah::config
