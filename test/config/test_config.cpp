// The one config reader: strictness (misspelt keys and wrong types refused with file, line and key path in
// every file kind), every shipped file loads, paths inside a controller file are relative to it, the
// estimator section, compiled-in defaults equal the shipped values, and the data-file search path.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/operator/command_script.h"
#include "apps/operator/operator_config.h"
#include "apps/operator/yaml_fields.h"
#include "config/config_reader.h"
#include "config/data_files.h"
#include "control/controller_config.h"
#include "estimation/estimator_config.h"
#include "heuristics/heuristic_params.h"
#include "model/robot_model.h"
#include "rpc/rpc_config.h"
#include "sim_ode/scenario.h"

namespace cheetah {
namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  EXPECT_TRUE(f.good()) << path;
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string temp_dir() {
  static std::string dir;
  if (dir.empty()) {
    char tmpl[] = "/tmp/cheetah_config_test_XXXXXX";
    dir = mkdtemp(tmpl);
  }
  return dir;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = temp_dir() + "/" + name;
  const std::size_t slash = path.find_last_of('/');
  std::system(("mkdir -p " + path.substr(0, slash)).c_str());
  std::ofstream(path) << text;
  return path;
}

// 1-based line of the first occurrence of `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

using Loader = std::function<void(const std::string&)>;

// The message of the exception a loader throws (any std::exception; the type is checked by the caller's
// loader wrapper), or "" when it loads.
std::string error_of(const Loader& load, const std::string& path) {
  try {
    load(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

struct Kind {
  const char* name;
  const char* shipped;
  Loader load;  // throws the kind's own exception type
  const char* key_text;      // a key as written in the shipped file ...
  const char* misspelt;      // ... and misspelt
  const char* full_misspelt; // the full key path in the message
  const char* value_text;    // a value as written ...
  const char* bad_value;     // ... replaced by a value of the wrong type
  const char* full_value;    // the full key path of that value
};

template <class E, class F>
Loader only(F f) {
  return [f](const std::string& p) {
    try {
      f(p);
    } catch (const E&) {
      throw;
    } catch (const std::exception& e) {
      throw std::logic_error(std::string("wrong exception type: ") + e.what());
    }
  };
}

std::vector<Kind> kinds() {
  return {
      {"robot", "config/robots/mini_cheetah.yaml", only<ModelError>([](auto p) { load_robot_model(p); }),
       "  body_width:", "  body_widht:", "lumped.body_widht", "foot_radius: 0.02", "foot_radius: [1, 2]",
       "leg_geometry.foot_radius"},
      {"controller", "config/controller/mini_cheetah.yaml",
       only<ModelError>([](auto p) { control::load_controller_config(p); }), "  height: 0.07", "  heigth: 0.07",
       "swing.heigth", "  omega: 0.0", "  omega: fast", "swing.omega"},
      {"rpc", "config/rpc/rpc.yaml", only<ModelError>([](auto p) { rpc::load_rpc_config(p); }), "  f_z_max:",
       "  fz_max:", "constraints.fz_max", "  num_segments: 10", "  num_segments: ten", "horizon.num_segments"},
      {"heuristics", "config/heuristics/mini_cheetah.yaml",
       only<ModelError>([](auto p) { load_heuristic_params(p); }), "capture_point:", "capture_pont:",
       "capture_pont", "  gain: 1.0", "  gain: {a: 1}", "capture_point.gain"},
      {"scenario", "config/scenarios/slippery.yaml", only<sim::ScenarioError>([](auto p) { sim::load_scenario(p); }),
       "mu:", "muu:", "ground.muu", "mu:", "mu: slippery", "ground.mu"},
      {"operator", "config/operator/limits.yaml",
       only<operator_app::ConfigError>([](auto p) { operator_app::load_operator_config(p); }), "  vx_step:",
       "  vx_stepp:", "keyboard.vx_stepp", "  deadband: 0.1", "  deadband: wide", "gamepad.deadband"},
  };
}

TEST(ConfigReader, MisspeltKeyInEveryFileKindIsRefusedWithFileLineAndKey) {
  for (const Kind& k : kinds()) {
    const std::string text = replace_once(read(k.shipped), k.key_text, k.misspelt);
    const std::string path = write(std::string("misspelt/") + k.name + ".yaml", text);
    const std::string msg = error_of(k.load, path);
    const std::string where = path + ":" + std::to_string(line_of(text, k.misspelt)) + ": key '" + k.full_misspelt + "'";
    EXPECT_NE(msg.find(where), std::string::npos) << k.name << ": " << msg << "\n  expected: " << where;
    EXPECT_NE(msg.find("unknown key (known: "), std::string::npos) << k.name << ": " << msg;
    EXPECT_EQ(msg.find("wrong exception type"), std::string::npos) << msg;
  }
}

TEST(ConfigReader, WrongTypeInEveryFileKindIsRefusedWithFileLineAndKey) {
  for (const Kind& k : kinds()) {
    const std::string shipped = read(k.shipped);
    // The scenario's value key and its misspelt key are the same word: replace the material's mu only.
    const std::string text = replace_once(shipped, k.value_text, k.bad_value);
    const std::string path = write(std::string("wrong_type/") + k.name + ".yaml", text);
    const std::string msg = error_of(k.load, path);
    const std::string where = path + ":" + std::to_string(line_of(text, k.bad_value)) + ": key '" + k.full_value + "'";
    EXPECT_NE(msg.find(where), std::string::npos) << k.name << ": " << msg << "\n  expected: " << where;
    EXPECT_EQ(msg.find("wrong exception type"), std::string::npos) << msg;
  }
}

TEST(ConfigReader, MissingKeyOutOfRangeAndBadYamlAreNamed) {
  const std::string rpc = read("config/rpc/rpc.yaml");
  std::string msg = error_of([](auto p) { rpc::load_rpc_config(p); },
                             write("missing_rpc.yaml", replace_once(rpc, "  tan_beta: 1.0", "")));
  EXPECT_NE(msg.find("key 'constraints.tan_beta': missing"), std::string::npos) << msg;
  msg = error_of([](auto p) { rpc::load_rpc_config(p); },
                 write("range_rpc.yaml", replace_once(rpc, "  mu: 0.5", "  mu: 50")));
  EXPECT_NE(msg.find("key 'constraints.mu': expected a number in [0.01, 5], got 50"), std::string::npos) << msg;
  msg = error_of([](auto p) { load_robot_model(p); }, write("bad.yaml", "name: [unclosed\n"));
  EXPECT_NE(msg.find("not valid YAML"), std::string::npos) << msg;
  msg = error_of([](auto p) { load_heuristic_params(p); }, temp_dir() + "/none.yaml");
  EXPECT_NE(msg.find("none.yaml: cannot open file"), std::string::npos) << msg;
  // The gait period adaptation (2.27) is on or off explicitly: a missing switch is refused, not defaulted.
  const std::string ctl = read("config/controller/mini_cheetah.yaml");
  msg = error_of([](auto p) { control::load_controller_config(p); },
                 write("missing_adapt.yaml", replace_once(ctl, "  period_adaptation: false", "")));
  EXPECT_NE(msg.find("key 'gait.period_adaptation': missing"), std::string::npos) << msg;
  // The adaptation block (thesis 4.33-4.34) is required, its list of laws too; unknown laws are refused.
  const std::size_t ad = ctl.find("\nadaptation:"), ad_end = ctl.find("\nsafety:");
  ASSERT_NE(ad, std::string::npos);
  msg = error_of([](auto p) { control::load_controller_config(p); },
                 write("missing_adaptation.yaml", ctl.substr(0, ad) + ctl.substr(ad_end)));
  EXPECT_NE(msg.find("key 'adaptation': missing"), std::string::npos) << msg;
  msg = error_of([](auto p) { control::load_controller_config(p); },
                 write("missing_enabled.yaml", replace_once(ctl, "  enabled: []", "")));
  EXPECT_NE(msg.find("key 'adaptation.enabled': missing"), std::string::npos) << msg;
  msg = error_of([](auto p) { control::load_controller_config(p); },
                 write("bad_law.yaml", replace_once(ctl, "  enabled: []", "  enabled: [pitch, yaw]")));
  EXPECT_NE(msg.find("adaptation.enabled': unknown adaptation 'yaw'"), std::string::npos) << msg;
  msg = error_of([](auto p) { control::load_controller_config(p); },
                 write("missing_k1.yaml", replace_once(ctl, "    k1: 0.5", "")));
  EXPECT_NE(msg.find("key 'adaptation.pitch.k1': missing"), std::string::npos) << msg;
  const control::ControllerConfig both = control::load_controller_config(
      write("both_laws.yaml", replace_once(ctl, "  enabled: []", "  enabled: [stepping, pitch]")));
  EXPECT_TRUE(both.adaptation.pitch && both.adaptation.stepping);
  // Keys in lists name their index.
  const std::string robot = read("config/robots/mini_cheetah.yaml");
  const std::string leg = replace_once(robot, "side: -1", "sides: -1");
  msg = error_of([](auto p) { load_robot_model(p); }, write("leg.yaml", leg));
  EXPECT_NE(msg.find(":" + std::to_string(line_of(leg, "sides")) + ": key 'legs[0].sides': unknown key"),
            std::string::npos)
      << msg;
}

std::vector<std::string> yaml_files(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") out.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  return out;
}

TEST(ConfigReader, EveryShippedConfigLoads) {
  int n = 0;
  for (const char* dir : {"config/robots", "config/experiments/robots"})
    for (const auto& f : yaml_files(dir)) {
      EXPECT_NO_THROW(load_robot_model(f)) << f;
      ++n;
    }
  for (const auto& f : yaml_files("config/rpc")) {
    EXPECT_NO_THROW(rpc::load_rpc_config(f)) << f;
    ++n;
  }
  for (const auto& f : yaml_files("config/heuristics")) {
    EXPECT_NO_THROW(load_heuristic_params(f)) << f;
    ++n;
  }
  for (const auto& f : yaml_files("config/controller")) {
    control::ControllerConfig c;
    ASSERT_NO_THROW(c = control::load_controller_config(f)) << f;
    EXPECT_NO_THROW(rpc::load_rpc_config(c.rpc_config)) << f;
    EXPECT_NO_THROW(load_heuristic_params(c.heuristics)) << f;
    ++n;
  }
  for (const char* dir : {"config/scenarios", "config/experiments/scenarios"})
    for (const auto& f : yaml_files(dir)) {
      EXPECT_NO_THROW(sim::load_scenario(f)) << f;
      ++n;
    }
  EXPECT_NO_THROW(operator_app::load_operator_config("config/operator/limits.yaml"));
  for (const char* f : {"config/operator/demo.yaml", "config/operator/test.yaml"})
    EXPECT_NO_THROW(operator_app::CommandScript::load_file(f)) << f;
  EXPECT_GE(n, 2 + 2 + 2 + 2 + 10);
}

TEST(ConfigReader, PathsInAControllerFileAreRelativeToIt) {
  // The shipped file names ../rpc/rpc.yaml; loaded from elsewhere, the controller file's own folder counts.
  const std::string ctrl = read("config/controller/mini_cheetah.yaml");
  const std::string dir = temp_dir() + "/tree";
  write("tree/rpc/mine.yaml", read("config/rpc/rpc.yaml"));
  write("tree/heuristics/mini_cheetah.yaml", read("config/heuristics/mini_cheetah.yaml"));
  const std::string path =
      write("tree/controller/mini_cheetah.yaml", replace_once(ctrl, "../rpc/rpc.yaml", "../rpc/mine.yaml"));
  const control::ControllerConfig c = control::load_controller_config(path);
  EXPECT_EQ(c.rpc_config, dir + "/controller/../rpc/mine.yaml");
  EXPECT_EQ(c.heuristics, dir + "/controller/../heuristics/mini_cheetah.yaml");
  EXPECT_NO_THROW(rpc::load_rpc_config(c.rpc_config));
  // From another current folder.
  char cwd[4096];
  ASSERT_NE(getcwd(cwd, sizeof cwd), nullptr);
  ASSERT_EQ(chdir("/"), 0);
  const control::ControllerConfig c2 = control::load_controller_config(path.substr(1));  // relative to "/"
  EXPECT_EQ(c2.rpc_config, dir.substr(1) + "/controller/../rpc/mine.yaml");
  EXPECT_NO_THROW(rpc::load_rpc_config(c2.rpc_config));
  ASSERT_EQ(chdir(cwd), 0);
  // Absolute paths stay as they are.
  const std::string abs = write("tree/controller/abs.yaml",
                                replace_once(ctrl, "../rpc/rpc.yaml", dir + "/rpc/mine.yaml"));
  EXPECT_EQ(control::load_controller_config(abs).rpc_config, dir + "/rpc/mine.yaml");
  // The shipped controllers name files that exist relative to them.
  const control::ControllerConfig shipped = control::load_controller_config("config/controller/mini_cheetah.yaml");
  EXPECT_EQ(shipped.rpc_config, "config/controller/../rpc/rpc.yaml");
}

TEST(ConfigReader, EstimatorSectionParsedAndAbsentGivesTheDefaults) {
  const std::string ctrl = read("config/controller/mini_cheetah.yaml");
  const StateEstimatorParams d;
  const StateEstimatorParams shipped = control::load_controller_config("config/controller/mini_cheetah.yaml").estimator;
  // No section (or the section of the shipped file, which may only restate defaults): today's estimator.
  const std::string no_section = ctrl.substr(0, ctrl.find("\nestimator:")) + "\n";
  const StateEstimatorParams absent =
      control::parse_controller_config(no_section, "config/controller/x.yaml").estimator;
  for (const StateEstimatorParams* p : {&absent, &shipped}) {
    EXPECT_EQ(p->kf.accel_noise, d.kf.accel_noise);
    EXPECT_EQ(p->kf.foot_height_noise, d.kf.foot_height_noise);
    EXPECT_EQ(p->kf.swing_noise_scale, d.kf.swing_noise_scale);
    EXPECT_EQ(p->contact.threshold, d.contact.threshold);
    EXPECT_EQ(p->contact.mu_fc, d.contact.mu_fc);
    EXPECT_EQ(p->contact.phase.sigma_c0, d.contact.phase.sigma_c0);
    EXPECT_EQ(p->orientation.kappa_ref, d.orientation.kappa_ref);
    EXPECT_EQ(p->orientation.use_imu_quaternion, d.orientation.use_imu_quaternion);
    EXPECT_EQ(p->events.late_grace_s, d.events.late_grace_s);
    EXPECT_EQ(p->force_observer.gain, d.force_observer.gain);
    EXPECT_EQ(p->use_force_observer, d.use_force_observer);
    EXPECT_EQ(p->trust_full_probability, d.trust_full_probability);
    EXPECT_EQ(p->accel_compensation_tau_s, d.accel_compensation_tau_s);
  }
  const std::string with = no_section +
                           "estimator:\n"
                           "  use_force_observer: false\n"
                           "  accel_compensation_tau: 0.0\n"
                           "  kalman: {accel_noise: 0.7, foot_height_noise: 0.01}\n"
                           "  contact: {threshold: 0.6, phase: {sigma_c0: 0.1}}\n"
                           "  orientation: {kappa_ref: 1.5, use_imu_quaternion: true}\n"
                           "  events: {late_grace: 0.02}\n"
                           "  force_observer: {gain: 100}\n";
  const StateEstimatorParams e = control::parse_controller_config(with, "x.yaml").estimator;
  EXPECT_FALSE(e.use_force_observer);
  EXPECT_EQ(e.accel_compensation_tau_s, 0.0);
  EXPECT_EQ(e.kf.accel_noise, 0.7);
  EXPECT_EQ(e.kf.foot_height_noise, 0.01);
  EXPECT_EQ(e.kf.foot_position_noise, d.kf.foot_position_noise);  // untouched keys keep their defaults
  EXPECT_EQ(e.contact.threshold, 0.6);
  EXPECT_EQ(e.contact.phase.sigma_c0, 0.1);
  EXPECT_EQ(e.contact.phase.sigma_c1, d.contact.phase.sigma_c1);
  EXPECT_EQ(e.orientation.kappa_ref, 1.5);
  EXPECT_TRUE(e.orientation.use_imu_quaternion);
  EXPECT_EQ(e.events.late_grace_s, 0.02);
  EXPECT_EQ(e.force_observer.gain, 100.0);
  // Strict like the rest of the file.
  const std::string typo = no_section + "estimator:\n  kalman:\n    accel_nosie: 0.7\n";
  const std::string msg = error_of([&](auto) { control::parse_controller_config(typo, "c.yaml"); }, "");
  EXPECT_NE(msg.find("c.yaml:" + std::to_string(line_of(typo, "accel_nosie")) +
                     ": key 'estimator.kalman.accel_nosie': unknown key"),
            std::string::npos)
      << msg;
}

TEST(ConfigReader, CompiledInDefaultsEqualTheShippedValues) {
  const rpc::RpcConfig f = rpc::load_rpc_config("config/rpc/rpc.yaml"), d;
  EXPECT_EQ(d.f_z_max, 200.0);  // the drift that was (150 in code)
  EXPECT_EQ(d.f_z_max, f.f_z_max);
#define SAME(field) EXPECT_EQ(d.field, f.field) << #field
  SAME(dt_nominal_s); SAME(num_segments); SAME(velocity_tau_s); SAME(velocity_deadband_mps);
  SAME(weights.Q); SAME(weights.R_foot); SAME(weights.R_force);
  SAME(mu); SAME(f_z_min); SAME(tan_beta); SAME(p_z_min); SAME(p_z_max);
  SAME(max_iterations); SAME(max_cpu_time_s); SAME(max_solve_time_s); SAME(tol); SAME(linear_solver);
  SAME(solve_time_filter_alpha); SAME(solve_time_initial_s); SAME(force_smoothing_tau_s);
  SAME(footstep_smoothing_tau_s); SAME(step_trigger_speed_mps); SAME(step_trigger_tilt_rad);
  SAME(settle_speed_mps); SAME(settle_tilt_rad); SAME(settle_time_s); SAME(recovery_gait); SAME(recovery_period_s);
#undef SAME
  const control::ControllerConfig c = control::load_controller_config("config/controller/mini_cheetah.yaml"), cd;
#define SAME(field) EXPECT_EQ(cd.field, c.field) << #field
  SAME(stand_up_time_s); SAME(stand_up_kp); SAME(stand_up_kd); SAME(damping_kd); SAME(stance_kd);
  SAME(swing_kp); SAME(swing_kd); SAME(swing_height_m); SAME(swing_omega); SAME(swing_zeta);
  SAME(seek_speed_mps); SAME(seek_depth_m); SAME(tracking.kp_p); SAME(tracking.kd_v); SAME(tracking.kp_theta);
  SAME(tracking.kd_rate); SAME(tracking.max_correction_N); SAME(hold_radius_m); SAME(hold_leak_s);
  SAME(hold_max_speed_mps); SAME(max_accel_mps2); SAME(max_yaw_accel_rps2); SAME(max_speed_mps);
  SAME(max_yaw_rate_rps); SAME(leg_timeout_s); SAME(max_tilt_rad); SAME(period_adaptation); SAME(alpha_max_rad);
  SAME(period_min_s); SAME(adaptation.pitch); SAME(adaptation.stepping);
  for (const auto& [d, f] : {std::pair{cd.adaptation.pitch_law, c.adaptation.pitch_law},
                             std::pair{cd.adaptation.stepping_law, c.adaptation.stepping_law}}) {
    EXPECT_EQ(d.k0, f.k0); EXPECT_EQ(d.k1, f.k1); EXPECT_EQ(d.v_min, f.v_min);
    EXPECT_EQ(d.max_step_a0, f.max_step_a0); EXPECT_EQ(d.max_step_a1, f.max_step_a1);
    EXPECT_EQ(d.range_a0, f.range_a0); EXPECT_EQ(d.range_a1, f.range_a1);
  }
#undef SAME
  const operator_app::OperatorConfig o = operator_app::load_operator_config("config/operator/limits.yaml"), od;
#define SAME(field) EXPECT_EQ(od.field, o.field) << #field
  SAME(vx_mps.min); SAME(vx_mps.max); SAME(vy_mps.min); SAME(vy_mps.max); SAME(yaw_rate_radps.min);
  SAME(yaw_rate_radps.max); SAME(body_height_m.min); SAME(body_height_m.max); SAME(publish_rate_hz);
  SAME(keyboard.vx_mps); SAME(keyboard.vy_mps); SAME(keyboard.yaw_rate_radps); SAME(gamepad.axis_vx);
  SAME(gamepad.axis_vy); SAME(gamepad.axis_yaw); SAME(gamepad.deadband); SAME(gamepad.button_stand_up);
  SAME(gamepad.button_estop); SAME(gamepad.button_stand); SAME(gamepad.button_locomotion);
  SAME(gamepad.button_gait_prev); SAME(gamepad.button_gait_next); SAME(gamepad.button_quit);
  SAME(gamepad.button_release_estop);
#undef SAME
}

TEST(DataFiles, NamesResolveThroughTheSearchPathAndPathsStayAsGiven) {
  EXPECT_EQ(config::find_data_file("robots", "config/robots/mini_cheetah.yaml"), "config/robots/mini_cheetah.yaml");
  EXPECT_EQ(config::find_data_file("robots", "my_robot.yaml"), "my_robot.yaml");
  // The test program is build/test/test_config: the repository's config/ is found from the executable, so the
  // current folder does not matter.
  char cwd[4096];
  ASSERT_NE(getcwd(cwd, sizeof cwd), nullptr);
  ASSERT_EQ(chdir("/"), 0);
  const std::string robot = config::find_data_file("robots", "mini_cheetah");
  const std::string scen = config::find_data_file("scenarios", "flat");
  ASSERT_EQ(chdir(cwd), 0);
  EXPECT_EQ(robot, std::string(cwd) + "/config/robots/mini_cheetah.yaml");
  EXPECT_EQ(scen, std::string(cwd) + "/config/scenarios/flat.yaml");
  EXPECT_NO_THROW(load_robot_model(robot));
  // CHEETAH_CONFIG_DIR comes first.
  write("data/robots/mini_cheetah.yaml", read("config/robots/mini_cheetah.yaml"));
  setenv("CHEETAH_CONFIG_DIR", (temp_dir() + "/data").c_str(), 1);
  EXPECT_EQ(config::find_data_file("robots", "mini_cheetah"), temp_dir() + "/data/robots/mini_cheetah.yaml");
  EXPECT_EQ(config::find_data_file("scenarios", "flat"), std::string(cwd) + "/config/scenarios/flat.yaml");
  unsetenv("CHEETAH_CONFIG_DIR");
}

// The weight blocks by name (cheetah-run --weight, the gain tuner): the loader's own names and order, one block
// replaced and nothing else, bad names and values refused with the name in the message.
TEST(RpcWeights, SetByNameReplacesOneBlockAndRefusesBadInput) {
  const rpc::RpcConfig c = rpc::load_rpc_config("config/rpc/rpc.yaml");
  rpc::RpcWeights w = c.weights;
  int block = 0;
  for (const char* name : rpc::kRpcWeightNames) {
    const Eigen::Vector3d v(1.0 + block, 2.0 + block, 3.0 + block);
    rpc::set_rpc_weight(&w, name, v);
    EXPECT_EQ(rpc::rpc_weight(w, name), v) << name;
    ++block;
  }
  EXPECT_EQ(w.Q.segment<3>(9), Eigen::Vector3d(4, 5, 6));  // Q_thetadot is Q's 4th block
  EXPECT_EQ(w.R_force, Eigen::Vector3d(6, 7, 8));
  rpc::RpcWeights one = c.weights;
  rpc::set_rpc_weight(&one, "Q_theta", Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(one.Q.segment<3>(3), Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(one.Q.head<3>(), c.weights.Q.head<3>());
  EXPECT_EQ(one.Q.tail<6>(), c.weights.Q.tail<6>());
  EXPECT_EQ(one.R_foot, c.weights.R_foot);
  const std::string unknown = error_of([&](auto) { rpc::set_rpc_weight(&one, "Q_x", Eigen::Vector3d(1, 1, 1)); }, "");
  EXPECT_NE(unknown.find("'Q_x'"), std::string::npos) << unknown;
  for (double bad : {-1.0, 2e8, std::nan("")}) {
    const std::string msg =
        error_of([&](auto) { rpc::set_rpc_weight(&one, "R_foot", Eigen::Vector3d(1, bad, 1)); }, "");
    EXPECT_NE(msg.find("'R_foot'"), std::string::npos) << msg;
  }
  EXPECT_EQ(one.R_foot, c.weights.R_foot);  // a refused value changes nothing
}

}  // namespace
}  // namespace cheetah
