// Robot file loader: every wrong or missing key is one ModelError line naming the file and the key; the
// scaled model scales as documented.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "model/robot_model.h"

using namespace cheetah;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Parses the Mini Cheetah file after `edit` changed it; returns the error message ("" when it loaded).
std::string error_after(const std::function<void(YAML::Node&)>& edit) {
  YAML::Node root = YAML::Load(read_text("config/robots/mini_cheetah.yaml"));
  edit(root);
  YAML::Emitter out;
  out << root;
  try {
    parse_robot_model(out.c_str(), "bad_robot.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

void expect_names_key(const std::string& msg, const std::string& key) {
  EXPECT_NE(msg.find("bad_robot.yaml"), std::string::npos) << msg;
  // The key itself, or one of its entries ('joints.gear_ratio[1]').
  const bool named = msg.find("'" + key + "'") != std::string::npos || msg.find("'" + key + "[") != std::string::npos;
  EXPECT_TRUE(named) << "key " << key << " not in: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "more than one line: " << msg;
}

}  // namespace

TEST(RobotModelLoader, UneditedFileLoads) { EXPECT_EQ(error_after([](YAML::Node&) {}), ""); }

TEST(RobotModelLoader, MissingKeysAreNamed) {
  expect_names_key(error_after([](YAML::Node& r) { r.remove("name"); }), "name");
  expect_names_key(error_after([](YAML::Node& r) { r.remove("trunk"); }), "trunk");
  expect_names_key(error_after([](YAML::Node& r) { r["lumped"].remove("mass"); }), "lumped.mass");
  expect_names_key(error_after([](YAML::Node& r) { r["links"]["thigh"].remove("mass"); }), "links.thigh.mass");
  expect_names_key(error_after([](YAML::Node& r) { r["links"].remove("shank"); }), "links.shank");
  expect_names_key(error_after([](YAML::Node& r) { r["joints"].remove("tau_max"); }), "joints.tau_max");
  expect_names_key(error_after([](YAML::Node& r) { r["legs"][1].remove("hip_B"); }), "legs[1].hip_B");
  expect_names_key(error_after([](YAML::Node& r) { r["nominal"].remove("q_stand"); }), "nominal.q_stand");
  expect_names_key(error_after([](YAML::Node& r) { r["leg_geometry"].remove("knee_link"); }),
                   "leg_geometry.knee_link");
}

TEST(RobotModelLoader, WrongTypesAreNamed) {
  expect_names_key(error_after([](YAML::Node& r) { r["lumped"]["mass"] = "heavy"; }), "lumped.mass");
  expect_names_key(error_after([](YAML::Node& r) { r["lumped"] = 9.0; }), "lumped");
  expect_names_key(error_after([](YAML::Node& r) {
                     r["lumped"]["inertia_B"] = YAML::Load("[0.1, 0.2]");
                   }),
                   "lumped.inertia_B");
  expect_names_key(error_after([](YAML::Node& r) { r["links"]["shank"]["com"] = "x"; }), "links.shank.com");
  expect_names_key(error_after([](YAML::Node& r) { r["nominal"]["body_height"] = YAML::Load("[0.3]"); }),
                   "nominal.body_height");
  expect_names_key(error_after([](YAML::Node& r) { r["legs"] = YAML::Load("{a: 1}"); }), "legs");
  expect_names_key(error_after([](YAML::Node& r) { r["legs"][0] = "FR"; }), "legs[0]");
  expect_names_key(error_after([](YAML::Node& r) { r["legs"][2]["name"] = YAML::Load("[1, 2]"); }),
                   "legs[2].name");
  expect_names_key(error_after([](YAML::Node& r) {
                     r["trunk"]["inertia"] = YAML::Load("[[1, 0, 0], [0, 1, 0], [0, 0, x]]");
                   }),
                   "trunk.inertia");
  expect_names_key(error_after([](YAML::Node& r) { r["joints"]["gear_ratio"] = YAML::Load("[6, [6], 9]"); }),
                   "joints.gear_ratio");
}

TEST(RobotModelLoader, OutOfRangeValuesAreNamed) {
  expect_names_key(error_after([](YAML::Node& r) { r["lumped"]["mass"] = -1.0; }), "lumped.mass");
  expect_names_key(error_after([](YAML::Node& r) { r["leg_geometry"]["hip_link"] = ".nan"; }),
                   "leg_geometry.hip_link");
  expect_names_key(error_after([](YAML::Node& r) { r["legs"][2]["side"] = 0.5; }), "legs[2].side");
  expect_names_key(error_after([](YAML::Node& r) { r["joints"]["q_min"][1] = 4.0; }), "joints.q_min");
  expect_names_key(error_after([](YAML::Node& r) {
                     r["trunk"]["inertia"] = YAML::Load("[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]");
                   }),
                   "trunk.inertia");  // not symmetric
  expect_names_key(error_after([](YAML::Node& r) {
                     r["links"]["abad"]["inertia"] = YAML::Load("[[1, 0, 0], [0, -1, 0], [0, 0, 1]]");
                   }),
                   "links.abad.inertia");  // not positive definite
  expect_names_key(error_after([](YAML::Node& r) { r["legs"] = YAML::Load("[]"); }), "legs");
  expect_names_key(error_after([](YAML::Node& r) { r["joints"]["tau_max"][2] = 0.0; }), "joints.tau_max");
}

TEST(RobotModelLoader, FileErrorsNameTheFile) {
  try {
    load_robot_model("config/robots/no_such_robot.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("config/robots/no_such_robot.yaml"), std::string::npos);
  }
  for (const char* text : {"[1, 2, 3]", "name: [unclosed", ""}) {
    try {
      parse_robot_model(text, "bad_robot.yaml");
      FAIL() << "no error for: " << text;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("bad_robot.yaml"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
}

TEST(RobotModelLoader, ErrorFromFileNamesPathAndKey) {
  std::string text = read_text("config/robots/cheetah3.yaml");
  const std::string from = "body_height: 0.48", to = "body_height: tall";
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, from.size(), to);
  const std::string path = ::testing::TempDir() + "broken_cheetah3.yaml";
  std::ofstream(path) << text;
  try {
    load_robot_model(path);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;  // "path:line: key ..."
    EXPECT_NE(msg.find("'nominal.body_height'"), std::string::npos) << msg;
  }
  std::remove(path.c_str());
}

TEST(RobotModelLoader, RightLegsAreMirrored) {
  const RobotModel m = load_robot_model("config/robots/mini_cheetah.yaml");
  const LegParams& fr = m.legs[0];
  const LegParams& fl = m.legs[1];
  EXPECT_DOUBLE_EQ(fr.abad.com.y(), -fl.abad.com.y());
  EXPECT_DOUBLE_EQ(fr.thigh.inertia(0, 1), -fl.thigh.inertia(0, 1));
  EXPECT_DOUBLE_EQ(fr.q_min[0], -fl.q_max[0]);
  EXPECT_DOUBLE_EQ(fr.q_max[0], -fl.q_min[0]);
  EXPECT_NEAR(m.multibody_mass(), 3.3 + 4 * (0.54 + 0.634 + 0.064), 1e-12);
}

TEST(RobotModelLoader, ScaledModelScalesAsDocumented) {
  const RobotModel m = load_robot_model("config/robots/cheetah3.yaml");
  const double k = 1.3, k3 = k * k * k, k5 = k3 * k * k;
  const RobotModel s = scaled_robot_model(m, k);
  EXPECT_NEAR(s.mass, k3 * m.mass, 1e-12);
  EXPECT_LT((s.inertia_B - k5 * m.inertia_B).norm(), 1e-12);
  EXPECT_NEAR(s.body_length, k * m.body_length, 1e-12);
  EXPECT_NEAR(s.nominal_body_height, k * m.nominal_body_height, 1e-12);
  EXPECT_NEAR(s.multibody_mass(), k3 * m.multibody_mass(), 1e-9);
  EXPECT_LT((s.trunk_size - k * m.trunk_size).norm(), 1e-12);
  for (int i = 0; i < m.num_legs(); ++i) {
    const LegParams &a = m.legs[i], &b = s.legs[i];
    // Same joint angles reach k times as far, with link inertia k^5 (rotors excluded: actuators unchanged).
    EXPECT_LT((foot_position_body(b, a.q_stand) - k * foot_position_body(a, a.q_stand)).norm(), 1e-12);
    LegParams a0 = a, b0 = b;
    a0.rotor_inertia.setZero();
    b0.rotor_inertia.setZero();
    EXPECT_LT((leg_mass_matrix(b0, a.q_stand) - k5 * leg_mass_matrix(a0, a.q_stand)).norm(), 1e-12);
    EXPECT_EQ(b.tau_max, a.tau_max);
    EXPECT_EQ(b.gear_ratio, a.gear_ratio);
    EXPECT_EQ(b.rotor_inertia, a.rotor_inertia);
    EXPECT_EQ(b.q_stand, a.q_stand);
    EXPECT_EQ(b.side, a.side);
  }
  EXPECT_THROW(scaled_robot_model(m, 0.0), ModelError);
  EXPECT_THROW(scaled_robot_model(m, -1.0), ModelError);
  EXPECT_THROW(scaled_robot_model(m, NAN), ModelError);
}
