// Robot parameter file loader.  Every missing or malformed key is a ModelError that names the file, the key
// and what was expected, so a user sees one clear line.
#include "model/robot_model.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

namespace cheetah {
namespace {

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw ModelError(origin_ + ": key '" + key + "': expected " + expected);
  }

  YAML::Node child(const YAML::Node& parent, const std::string& parent_key, const std::string& key) const {
    const std::string full = parent_key.empty() ? key : parent_key + "." + key;
    if (!parent.IsMap()) fail(parent_key, "a mapping");
    YAML::Node n = parent[key];
    if (!n) fail(full, "a value (missing)");
    return n;
  }

  double number(const YAML::Node& parent, const std::string& pkey, const std::string& key, double lo,
                double hi) const {
    const std::string full = pkey.empty() ? key : pkey + "." + key;
    YAML::Node n = child(parent, pkey, key);
    double v = 0.0;
    try {
      if (!n.IsScalar()) fail(full, "a number");
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(full, "a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "a number in [" << lo << ", " << hi << "], got " << n.Scalar();
      fail(full, os.str());
    }
    return v;
  }

  Eigen::Vector3d vec3(const YAML::Node& parent, const std::string& pkey, const std::string& key, double lo,
                       double hi) const {
    const std::string full = pkey.empty() ? key : pkey + "." + key;
    YAML::Node n = child(parent, pkey, key);
    if (!n.IsSequence() || n.size() != 3) fail(full, "a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(full, "a list of 3 numbers");
      }
      if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi) {
        std::ostringstream os;
        os << "numbers in [" << lo << ", " << hi << "]";
        fail(full, os.str());
      }
    }
    return v;
  }

  Eigen::Matrix3d mat3(const YAML::Node& parent, const std::string& pkey, const std::string& key) const {
    const std::string full = pkey.empty() ? key : pkey + "." + key;
    YAML::Node n = child(parent, pkey, key);
    if (!n.IsSequence() || n.size() != 3) fail(full, "a 3x3 matrix as 3 rows of 3 numbers");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      if (!n[r].IsSequence() || n[r].size() != 3) fail(full, "a 3x3 matrix as 3 rows of 3 numbers");
      for (int c = 0; c < 3; ++c) {
        try {
          m(r, c) = n[r][c].as<double>();
        } catch (const YAML::Exception&) {
          fail(full, "a 3x3 matrix of numbers");
        }
      }
    }
    if (!m.allFinite() || (m - m.transpose()).norm() > 1e-9 * (1.0 + m.norm()))
      fail(full, "a finite symmetric matrix");
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
    if (es.eigenvalues().minCoeff() <= 0.0) fail(full, "a positive-definite inertia");
    return m;
  }

  LinkInertia link(const YAML::Node& parent, const std::string& pkey, const std::string& key) const {
    const std::string full = pkey.empty() ? key : pkey + "." + key;
    YAML::Node n = child(parent, pkey, key);
    LinkInertia li;
    li.mass = number(n, full, "mass", 1e-6, 1e4);
    li.com = vec3(n, full, "com", -10, 10);
    li.inertia = mat3(n, full, "inertia");
    return li;
  }

 private:
  std::string origin_;
};

// Mirror a left-leg link description to the right side (y -> -y).
LinkInertia mirrored(const LinkInertia& li, double side) {
  if (side > 0) return li;
  LinkInertia m = li;
  const Eigen::Matrix3d S = Eigen::Vector3d(1, -1, 1).asDiagonal();
  m.com = S * li.com;
  m.inertia = S * li.inertia * S;
  return m;
}

}  // namespace

double RobotModel::multibody_mass() const {
  double m = trunk.mass;
  for (const auto& l : legs) m += l.abad.mass + l.thigh.mass + l.shank.mass;
  return m;
}

RobotModel parse_robot_model(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ModelError(origin + ": not valid YAML: " + e.what());
  }
  Reader r(origin);
  if (!root || !root.IsMap()) throw ModelError(origin + ": expected a YAML mapping at the top level");

  RobotModel m;
  m.source_file = origin;
  YAML::Node name = r.child(root, "", "name");
  if (!name.IsScalar() || name.Scalar().empty()) r.fail("name", "a non-empty string");
  m.name = name.Scalar();

  YAML::Node lumped = r.child(root, "", "lumped");
  m.mass = r.number(lumped, "lumped", "mass", 1e-3, 1e4);
  m.inertia_B = r.vec3(lumped, "lumped", "inertia_B", 1e-9, 1e4).asDiagonal();
  m.body_length = r.number(lumped, "lumped", "body_length", 1e-3, 10);
  m.body_width = r.number(lumped, "lumped", "body_width", 1e-3, 10);
  m.body_height = r.number(lumped, "lumped", "body_height", 1e-3, 10);

  YAML::Node trunk = r.child(root, "", "trunk");
  m.trunk.mass = r.number(trunk, "trunk", "mass", 1e-3, 1e4);
  m.trunk.com = r.vec3(trunk, "trunk", "com_B", -10, 10);
  m.trunk.inertia = r.mat3(trunk, "trunk", "inertia");
  m.trunk_size = r.vec3(trunk, "trunk", "size", 1e-3, 10);

  YAML::Node geo = r.child(root, "", "leg_geometry");
  const double l_abad = r.number(geo, "leg_geometry", "abad_link", 0, 5);
  const double l_hip = r.number(geo, "leg_geometry", "hip_link", 1e-3, 5);
  const double l_knee = r.number(geo, "leg_geometry", "knee_link", 1e-3, 5);
  const double knee_y = r.number(geo, "leg_geometry", "knee_y_offset", -1, 1);
  const double foot_r = r.number(geo, "leg_geometry", "foot_radius", 0, 1);

  YAML::Node links = r.child(root, "", "links");
  const LinkInertia abad = r.link(links, "links", "abad");
  const LinkInertia thigh = r.link(links, "links", "thigh");
  const LinkInertia shank = r.link(links, "links", "shank");

  YAML::Node joints = r.child(root, "", "joints");
  const Eigen::Vector3d q_min = r.vec3(joints, "joints", "q_min", -10, 10);
  const Eigen::Vector3d q_max = r.vec3(joints, "joints", "q_max", -10, 10);
  for (int j = 0; j < 3; ++j)
    if (q_min[j] >= q_max[j]) r.fail("joints.q_min", "each entry below joints.q_max");
  const Eigen::Vector3d tau_max = r.vec3(joints, "joints", "tau_max", 1e-6, 1e5);
  const Eigen::Vector3d gear = r.vec3(joints, "joints", "gear_ratio", 1e-3, 1e4);
  const Eigen::Vector3d rotor = r.vec3(joints, "joints", "rotor_inertia", 0, 10);
  const Eigen::Vector3d damping = r.vec3(joints, "joints", "damping", 0, 1e3);
  const Eigen::Vector3d friction = r.vec3(joints, "joints", "dry_friction", 0, 1e3);
  const Eigen::Vector3d qd_max = r.vec3(joints, "joints", "qd_max", 1e-3, 1e4);

  YAML::Node nominal = r.child(root, "", "nominal");
  const Eigen::Vector3d q_stand = r.vec3(nominal, "nominal", "q_stand", -10, 10);
  m.nominal_body_height = r.number(nominal, "nominal", "body_height", 1e-3, 10);

  YAML::Node legs = r.child(root, "", "legs");
  if (!legs.IsSequence() || legs.size() < 1 || legs.size() > 8) r.fail("legs", "a list of 1 to 8 legs");
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const std::string key = "legs[" + std::to_string(i) + "]";
    LegParams L;
    YAML::Node ln = legs[i];
    YAML::Node lname = r.child(ln, key, "name");
    if (!lname.IsScalar() || lname.Scalar().empty()) r.fail(key + ".name", "a non-empty string");
    L.name = lname.Scalar();
    L.hip_B = r.vec3(ln, key, "hip_B", -10, 10);
    L.side = r.number(ln, key, "side", -1, 1);
    if (L.side != 1.0 && L.side != -1.0) r.fail(key + ".side", "1 (left) or -1 (right)");
    L.l_abad = l_abad;
    L.l_hip = l_hip;
    L.l_knee = l_knee;
    L.knee_y_offset = knee_y;
    L.foot_radius = foot_r;
    L.abad = mirrored(abad, L.side);
    L.thigh = mirrored(thigh, L.side);
    L.shank = mirrored(shank, L.side);
    // The abad range mirrors for right legs: outward is negative on the left, positive on the right.
    L.q_min = q_min;
    L.q_max = q_max;
    if (L.side < 0) {
      L.q_min[0] = -q_max[0];
      L.q_max[0] = -q_min[0];
    }
    L.tau_max = tau_max;
    L.gear_ratio = gear;
    L.rotor_inertia = rotor;
    L.damping = damping;
    L.dry_friction = friction;
    L.qd_max = qd_max;
    L.q_stand = q_stand;
    L.q_stand[0] = L.side * q_stand[0] + 0.0;  // + 0.0: no negative zero for a mirrored 0
    m.legs.push_back(L);
  }
  return m;
}

RobotModel load_robot_model(const std::string& path) {
  YAML::Node probe;
  std::string text;
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw ModelError(path + ": cannot open robot file");
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
  }
  return parse_robot_model(text, path);
}

RobotModel scaled_robot_model(const RobotModel& in, double k) {
  if (!(k > 0.0) || !std::isfinite(k)) throw ModelError("scaled_robot_model: scale must be a positive number");
  RobotModel m = in;
  const double k3 = k * k * k, k5 = k3 * k * k;
  auto scale_link = [&](LinkInertia& li) {
    li.mass *= k3;
    li.com *= k;
    li.inertia *= k5;
  };
  m.mass *= k3;
  m.inertia_B *= k5;
  m.body_length *= k;
  m.body_width *= k;
  m.body_height *= k;
  scale_link(m.trunk);
  m.trunk_size *= k;
  m.nominal_body_height *= k;
  for (auto& L : m.legs) {
    L.hip_B *= k;
    L.l_abad *= k;
    L.l_hip *= k;
    L.l_knee *= k;
    L.knee_y_offset *= k;
    L.foot_radius *= k;
    scale_link(L.abad);
    scale_link(L.thigh);
    scale_link(L.shank);
  }
  return m;
}

}  // namespace cheetah
