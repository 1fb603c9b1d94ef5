// Robot parameter file loader (config/robots/*.yaml) over the one config reader: every key is required, an
// unknown key or a bad value is a ModelError naming the file, the line and the key.
#include "model/robot_model.h"

#include <cmath>

#include "config/config_reader.h"

namespace cheetah {
namespace {

constexpr config::Raise kRaise = &config::raise_as<ModelError>;

// An inertia: symmetric and positive definite.
Eigen::Matrix3d inertia(const config::Map& m, const std::string& key) {
  const Eigen::Matrix3d I = m.matrix3(key);
  if ((I - I.transpose()).norm() > 1e-9 * (1.0 + I.norm())) m.fail(key, "expected a finite symmetric matrix");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  if (es.eigenvalues().minCoeff() <= 0.0) m.fail(key, "expected a positive-definite inertia");
  return I;
}

LinkInertia link(const config::Map& links, const std::string& key) {
  const config::Map n = links.map(key, {"mass", "com", "inertia"});
  LinkInertia li;
  li.mass = n.number("mass", 1e-6, 1e4);
  li.com = n.vec<3>("com", -10, 10);
  li.inertia = inertia(n, "inertia");
  return li;
}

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

namespace {

RobotModel parse_document(const config::Document& doc) {
  const config::Map root =
      doc.root({"name", "lumped", "trunk", "leg_geometry", "links", "joints", "nominal", "legs", "actuators"});
  RobotModel m;
  m.source_file = doc.origin();
  m.name = root.text("name");
  if (root.has("actuators")) m.actuator_file = root.file_path("actuators");

  const config::Map lumped = root.map("lumped", {"mass", "inertia_B", "body_length", "body_width", "body_height"});
  m.mass = lumped.number("mass", 1e-3, 1e4);
  m.inertia_B = lumped.vec<3>("inertia_B", 1e-9, 1e4).asDiagonal();
  m.body_length = lumped.number("body_length", 1e-3, 10);
  m.body_width = lumped.number("body_width", 1e-3, 10);
  m.body_height = lumped.number("body_height", 1e-3, 10);

  const config::Map trunk = root.map("trunk", {"mass", "com_B", "inertia", "size"});
  m.trunk.mass = trunk.number("mass", 1e-3, 1e4);
  m.trunk.com = trunk.vec<3>("com_B", -10, 10);
  m.trunk.inertia = inertia(trunk, "inertia");
  m.trunk_size = trunk.vec<3>("size", 1e-3, 10);

  const config::Map geo =
      root.map("leg_geometry", {"abad_link", "hip_link", "knee_link", "knee_y_offset", "foot_radius",
                                "thigh_radius", "shank_radius"});
  const double l_abad = geo.number("abad_link", 0, 5);
  const double l_hip = geo.number("hip_link", 1e-3, 5);
  const double l_knee = geo.number("knee_link", 1e-3, 5);
  const double knee_y = geo.number("knee_y_offset", -1, 1);
  const double foot_r = geo.number("foot_radius", 0, 1);
  const double thigh_r = geo.number("thigh_radius", 0, 1);
  const double shank_r = geo.number("shank_radius", 0, 1);

  const config::Map links = root.map("links", {"abad", "thigh", "shank"});
  const LinkInertia abad = link(links, "abad");
  const LinkInertia thigh = link(links, "thigh");
  const LinkInertia shank = link(links, "shank");

  const config::Map joints = root.map("joints", {"q_min", "q_max", "tau_max", "gear_ratio", "rotor_inertia",
                                                 "damping", "dry_friction", "qd_max"});
  const Eigen::Vector3d q_min = joints.vec<3>("q_min", -10, 10);
  const Eigen::Vector3d q_max = joints.vec<3>("q_max", -10, 10);
  for (int j = 0; j < 3; ++j)
    if (q_min[j] >= q_max[j]) joints.fail("q_min", "expected each entry below joints.q_max");
  const Eigen::Vector3d tau_max = joints.vec<3>("tau_max", 1e-6, 1e5);
  const Eigen::Vector3d gear = joints.vec<3>("gear_ratio", 1e-3, 1e4);
  const Eigen::Vector3d rotor = joints.vec<3>("rotor_inertia", 0, 10);
  const Eigen::Vector3d damping = joints.vec<3>("damping", 0, 1e3);
  const Eigen::Vector3d friction = joints.vec<3>("dry_friction", 0, 1e3);
  const Eigen::Vector3d qd_max = joints.vec<3>("qd_max", 1e-3, 1e4);

  const config::Map nominal = root.map("nominal", {"q_stand", "body_height"});
  const Eigen::Vector3d q_stand = nominal.vec<3>("q_stand", -10, 10);
  m.nominal_body_height = nominal.number("body_height", 1e-3, 10);

  for (const config::Map& ln : root.map_list("legs", {"name", "hip_B", "side"}, 1, 8)) {
    LegParams L;
    L.name = ln.text("name");
    L.hip_B = ln.vec<3>("hip_B", -10, 10);
    L.side = ln.number("side", -1, 1);
    if (L.side != 1.0 && L.side != -1.0) ln.fail("side", "expected 1 (left) or -1 (right)");
    L.l_abad = l_abad;
    L.l_hip = l_hip;
    L.l_knee = l_knee;
    L.knee_y_offset = knee_y;
    L.foot_radius = foot_r;
    L.thigh_radius = thigh_r;
    L.shank_radius = shank_r;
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

}  // namespace

RobotModel parse_robot_model(const std::string& yaml_text, const std::string& origin) {
  return parse_document(config::Document::parse(yaml_text, origin, kRaise));
}

RobotModel load_robot_model(const std::string& path) {
  return parse_document(config::Document::load(path, kRaise));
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
    L.thigh_radius *= k;
    L.shank_radius *= k;
    scale_link(L.abad);
    scale_link(L.thigh);
    scale_link(L.shank);
  }
  return m;
}

}  // namespace cheetah
