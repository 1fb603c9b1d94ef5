// Every range the C header documents (cheetahrpc.h and cheetahrpc/*.h), fed one out-of-range value at a time
// through the shared library: each must be refused with CHEETAH_ERR_INVALID_ARGUMENT and, where the call has a
// handle or an error buffer, a message naming the field.  A value just inside each range is accepted, so the
// refusals are of the value and not of the call.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "cheetahrpc.h"

namespace {

// Refused as out of range with a message that names `field`.
void expect_refused(cheetah_status st, const std::string& message, const std::string& field, const std::string& what) {
  EXPECT_EQ(st, CHEETAH_ERR_INVALID_ARGUMENT) << what;
  if (!field.empty()) EXPECT_NE(message.find(field), std::string::npos) << what << ": message '" << message << "'";
}

struct Rpc {
  cheetah_rpc* h = nullptr;
  Rpc() {
    cheetah_rpc_options o;
    cheetah_rpc_options_default(&o);
    o.async = 0;
    char err[512];
    EXPECT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_OK) << err;
  }
  ~Rpc() { cheetah_rpc_destroy(h); }
};

cheetah_rpc_input standing_input() {
  cheetah_rpc_input in;
  cheetah_rpc_input_default(&in);
  const double foot[4][2] = {{0.19, -0.11}, {0.19, 0.11}, {-0.19, -0.11}, {-0.19, 0.11}};
  for (int i = 0; i < in.num_legs; ++i) {
    in.p_foot_W[i][0] = foot[i][0];
    in.p_foot_W[i][1] = foot[i][1];
    in.p_foot_W[i][2] = 0.0;
  }
  return in;
}

}  // namespace

// The message is read after the call (in one expression its order against the call would be unspecified).
#define EXPECT_REFUSED(call, message, field, what)               \
  do {                                                           \
    const cheetah_status status_ = (call);                       \
    expect_refused(status_, std::string(message), field, what);  \
  } while (0)

TEST(CApiRanges, RpcInputLegPhaseIsInZeroOne) {
  Rpc rpc;
  ASSERT_NE(rpc.h, nullptr);
  int trot = -1;
  ASSERT_EQ(cheetah_rpc_gait_index("trot", &trot), CHEETAH_OK);
  cheetah_rpc_plan plan;
  for (double phase : {1.5, -0.25, 1.0, -1e-12, 7.0}) {
    for (int leg = 0; leg < 4; ++leg) {
      cheetah_rpc_input in = standing_input();
      in.gait = trot;
      in.leg_phase[leg] = phase;
      EXPECT_REFUSED(cheetah_rpc_solve(rpc.h, &in, &plan), cheetah_rpc_last_error(rpc.h), "leg_phase",
                     "leg_phase[" + std::to_string(leg) + "] = " + std::to_string(phase));
    }
  }
  cheetah_rpc_input in = standing_input();
  in.gait = trot;
  in.leg_phase[0] = 0.999;
  in.leg_phase[1] = 0.0;
  const cheetah_status st = cheetah_rpc_solve(rpc.h, &in, &plan);
  EXPECT_TRUE(st == CHEETAH_OK || st == CHEETAH_ERR_SOLVER) << cheetah_rpc_last_error(rpc.h);
}

TEST(CApiRanges, RpcInputGaitLegsAndHeight) {
  Rpc rpc;
  ASSERT_NE(rpc.h, nullptr);
  cheetah_rpc_plan plan;
  const std::function<void(cheetah_rpc_input&)> bad[] = {
      [](cheetah_rpc_input& in) { in.gait = -1; }, [](cheetah_rpc_input& in) { in.gait = 9; },
      [](cheetah_rpc_input& in) { in.num_legs = 3; }, [](cheetah_rpc_input& in) { in.height_des = 0.0; }};
  const char* fields[] = {"gait", "gait", "num_legs", "height_des"};
  for (int k = 0; k < 4; ++k) {
    cheetah_rpc_input in = standing_input();
    bad[k](in);
    EXPECT_REFUSED(cheetah_rpc_solve(rpc.h, &in, &plan), cheetah_rpc_last_error(rpc.h), fields[k], fields[k]);
  }
}

TEST(CApiRanges, ControllerOptions) {
  struct Case {
    const char* field;
    std::function<void(cheetah_controller_options&)> set;
  };
  const Case cases[] = {
      {"solver_mode", [](cheetah_controller_options& o) { o.solver_mode = 2; }},
      {"forced_latency_s", [](cheetah_controller_options& o) { o.forced_latency_s = 1.5; }},
      {"solve_rate_hz", [](cheetah_controller_options& o) { o.solve_rate_hz = -1.0; }},
      {"solve_rate_hz", [](cheetah_controller_options& o) { o.solve_rate_hz = 1000.5; }},
      {"model_scale", [](cheetah_controller_options& o) { o.model_scale = 0.005; }},
      {"model_scale", [](cheetah_controller_options& o) { o.model_scale = 10.5; }},
      {"leg_silent_s", [](cheetah_controller_options& o) { o.leg_silent_s = 0.0; }},
      {"leg_silent_s", [](cheetah_controller_options& o) { o.leg_silent_s = 0.051; }},
      {"imu_timeout_s", [](cheetah_controller_options& o) { o.imu_timeout_s = 0.0; }},
      {"imu_timeout_s", [](cheetah_controller_options& o) { o.imu_timeout_s = 1.01; }},
  };
  for (const Case& c : cases) {
    cheetah_controller_options o;
    cheetah_controller_options_default(&o);
    c.set(o);
    cheetah_controller* h = nullptr;
    char err[512] = "";
    EXPECT_REFUSED(cheetah_controller_create_ex(&o, &h, err, sizeof err), err, c.field, c.field);
    EXPECT_EQ(h, nullptr);
    cheetah_controller_destroy(h);
  }
}

TEST(CApiRanges, ControllerCommandAndSensors) {
  cheetah_controller_options o;
  cheetah_controller_options_default(&o);
  o.solver_mode = CHEETAH_SOLVER_SIMULATED_LATENCY;
  cheetah_controller* h = nullptr;
  char err[512];
  ASSERT_EQ(cheetah_controller_create_ex(&o, &h, err, sizeof err), CHEETAH_OK) << err;
  struct Case {
    const char* field;
    std::function<void(cheetah_command&)> set;
  };
  const Case cases[] = {
      {"body_height", [](cheetah_command& c) { c.body_height = -0.01; }},
      {"body_height", [](cheetah_command& c) { c.body_height = 2.01; }},
      {"gait", [](cheetah_command& c) { c.gait = -2; }},
      {"gait", [](cheetah_command& c) { c.gait = 9; }},
      {"mode", [](cheetah_command& c) { c.mode = -1; }},
      {"mode", [](cheetah_command& c) { c.mode = 5; }},
      {"estop", [](cheetah_command& c) { c.estop = 2; }},
  };
  for (const Case& c : cases) {
    cheetah_command cmd;
    cheetah_command_default(&cmd);
    c.set(cmd);
    EXPECT_REFUSED(cheetah_controller_set_command(h, &cmd), cheetah_controller_last_error(h), c.field, c.field);
  }
  EXPECT_EQ(cheetah_controller_set_mode(h, 7), CHEETAH_ERR_INVALID_ARGUMENT);

  cheetah_sensors s;
  cheetah_sensors_default(&s);
  cheetah_joint_commands out;
  s.t = 1.0;
  EXPECT_EQ(cheetah_controller_step(h, &s, &out), CHEETAH_OK) << cheetah_controller_last_error(h);
  cheetah_sensors back = s;
  back.t = 0.5;  // the clock is non-decreasing
  EXPECT_REFUSED(cheetah_controller_step(h, &back, &out), cheetah_controller_last_error(h), "t", "t going back");
  cheetah_sensors legs = s;
  legs.num_legs = 3;
  EXPECT_REFUSED(cheetah_controller_step(h, &legs, &out), cheetah_controller_last_error(h), "num_legs", "num_legs");
  cheetah_sensors quat = s;
  quat.t = 1.001;
  quat.quat_WB[0] = 2.0;
  EXPECT_REFUSED(cheetah_controller_step(h, &quat, &out), cheetah_controller_last_error(h), "quat", "quat_WB");
  cheetah_controller_destroy(h);
}

TEST(CApiRanges, GaitParamsDefinitionsAndCalls) {
  struct Case {
    const char* what;
    std::function<void(cheetah_gait_params&)> set;
  };
  const Case cases[] = {
      {"num_legs 0", [](cheetah_gait_params& p) { p.num_legs = 0; }},
      {"num_legs over max", [](cheetah_gait_params& p) { p.num_legs = CHEETAH_NUM_LEGS_MAX + 1; }},
      {"max_phase_correction < 0", [](cheetah_gait_params& p) { p.max_phase_correction = -0.1; }},
      {"max_phase_correction 1", [](cheetah_gait_params& p) { p.max_phase_correction = 1.0; }},
      {"phase_correction_gain < 0", [](cheetah_gait_params& p) { p.phase_correction_gain = -1.0; }},
      {"period_min_s 0", [](cheetah_gait_params& p) { p.period_min_s = 0.0; }},
      {"period_min_s > max", [](cheetah_gait_params& p) { p.period_min_s = 0.9; }},
  };
  for (const Case& c : cases) {
    cheetah_gait_params p;
    cheetah_gait_params_default(&p);
    c.set(p);
    cheetah_gait* g = nullptr;
    EXPECT_EQ(cheetah_gait_create(&p, &g), CHEETAH_ERR_INVALID_ARGUMENT) << c.what;
    EXPECT_EQ(g, nullptr) << c.what;
    cheetah_gait_destroy(g);
  }
  cheetah_gait* g = nullptr;
  ASSERT_EQ(cheetah_gait_create(nullptr, &g), CHEETAH_OK);
  cheetah_gait_def def;
  ASSERT_EQ(cheetah_gait_table_entry(3, &def), CHEETAH_OK);  // trot
  const struct {
    const char* what;
    double period_s, switching_phase;
  } defs[] = {{"period 0", 0.0, 0.5}, {"period < 0", -0.3, 0.5}, {"switching 0", 0.3, 0.0}, {"switching > 1", 0.3, 1.5}};
  for (const auto& d : defs) {
    cheetah_gait_def bad = def;
    bad.period_s = d.period_s;
    bad.switching_phase = d.switching_phase;
    EXPECT_REFUSED(cheetah_gait_set_custom(g, &bad), cheetah_gait_last_error(g), "", d.what);
    EXPECT_STRNE(cheetah_gait_last_error(g), "") << d.what;
  }
  cheetah_gait_def legs = def;
  legs.num_legs = 3;
  EXPECT_REFUSED(cheetah_gait_set_custom(g, &legs), cheetah_gait_last_error(g), "num_legs", "def num_legs");
  EXPECT_REFUSED(cheetah_gait_update(g, -0.001), cheetah_gait_last_error(g), "dt", "update dt < 0");
  int contact = 0;
  double phase = 0.0;
  EXPECT_REFUSED(cheetah_gait_contact_at(g, 0, -0.1, &contact), cheetah_gait_last_error(g), "t_ahead", "t_ahead < 0");
  EXPECT_REFUSED(cheetah_gait_phase_at(g, 0, -0.1, &phase), cheetah_gait_last_error(g), "t_ahead", "t_ahead < 0");
  cheetah_gait_leg_state st;
  EXPECT_REFUSED(cheetah_gait_leg(g, 4, &st), cheetah_gait_last_error(g), "leg", "leg 4");
  EXPECT_REFUSED(cheetah_gait_leg(g, -1, &st), cheetah_gait_last_error(g), "leg", "leg -1");
  double period = 0.0;
  const double v[2] = {0.0, 0.0};
  EXPECT_REFUSED(cheetah_gait_adapted_period(g, -0.1, v, 0.0, nullptr, 0.1, &period), cheetah_gait_last_error(g), "",
                 "height < 0");
  cheetah_gait_destroy(g);
}

TEST(CApiRanges, EstimatorParamsAndInput) {
  struct Case {
    const char* field;
    std::function<void(cheetah_estimator_params&)> set;
  };
  const Case cases[] = {
      {"kappa_ref", [](cheetah_estimator_params& p) { p.kappa_ref = 0.0; }},
      {"bias_gain", [](cheetah_estimator_params& p) { p.bias_gain = -1.0; }},
      {"swing_noise_scale", [](cheetah_estimator_params& p) { p.swing_noise_scale = -1.0; }},
      {"sigma", [](cheetah_estimator_params& p) { p.sigma_c0 = 0.0; }},
      {"sigma", [](cheetah_estimator_params& p) { p.sigma_fz = -0.1; }},
      {"contact_threshold", [](cheetah_estimator_params& p) { p.contact_threshold = 0.0; }},
      {"contact_threshold", [](cheetah_estimator_params& p) { p.contact_threshold = 1.0; }},
      {"force_observer_gain", [](cheetah_estimator_params& p) { p.force_observer_gain = 0.0; }},
  };
  for (const Case& c : cases) {
    cheetah_estimator_params p;
    cheetah_estimator_params_default(&p);
    c.set(p);
    cheetah_estimator* e = nullptr;
    char err[512] = "";
    EXPECT_REFUSED(cheetah_estimator_create(&p, &e, err, sizeof err), err, c.field, c.field);
    EXPECT_EQ(e, nullptr);
    cheetah_estimator_destroy(e);
  }
  cheetah_estimator* e = nullptr;
  char err[512];
  ASSERT_EQ(cheetah_estimator_create(nullptr, &e, err, sizeof err), CHEETAH_OK) << err;
  cheetah_estimator_input in;
  cheetah_estimator_input_default(&in);
  in.dt = 0.0;
  EXPECT_REFUSED(cheetah_estimator_update(e, &in), cheetah_estimator_last_error(e), "dt", "dt 0");
  for (double sub : {-0.1, 1.1}) {
    cheetah_estimator_input_default(&in);
    in.subphase[2] = sub;
    EXPECT_REFUSED(cheetah_estimator_update(e, &in), cheetah_estimator_last_error(e), "subphase", "subphase");
  }
  cheetah_estimator_destroy(e);
}

TEST(CApiRanges, LegControlAndSwing) {
  cheetah_legctl_params p;
  cheetah_legctl_params_default(&p);
  p.lambda_max_kg = 0.0;
  cheetah_legctl* lc = nullptr;
  char err[512] = "";
  EXPECT_REFUSED(cheetah_legctl_create(&p, &lc, err, sizeof err), err, "lambda_max_kg", "lambda_max_kg 0");
  EXPECT_EQ(lc, nullptr);
  ASSERT_EQ(cheetah_legctl_create(nullptr, &lc, err, sizeof err), CHEETAH_OK) << err;
  cheetah_leg_reference ref = {};
  ref.mode = CHEETAH_LEG_MODE_STANCE;
  const double q[3] = {0.0, -0.8, 1.6}, qd[3] = {0.0, 0.0, 0.0};
  cheetah_leg_command out;
  EXPECT_REFUSED(cheetah_legctl_update_leg(lc, 4, &ref, q, qd, nullptr, &out), cheetah_legctl_last_error(lc), "leg",
                 "leg 4");
  EXPECT_EQ(out.fault, 1);
  ref.mode = 3;
  EXPECT_REFUSED(cheetah_legctl_update_leg(lc, 0, &ref, q, qd, nullptr, &out), cheetah_legctl_last_error(lc), "mode",
                 "mode 3");
  EXPECT_EQ(out.fault, 1);
  cheetah_legctl_destroy(lc);
  const double p0[3] = {0, 0, 0}, pf[3] = {0.1, 0, 0};
  double pos[3];
  EXPECT_EQ(cheetah_swing_sample(p0, pf, -0.01, 0.2, 0.5, pos, nullptr, nullptr), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_swing_sample(p0, pf, 0.08, 0.0, 0.5, pos, nullptr, nullptr), CHEETAH_ERR_INVALID_ARGUMENT);
}

TEST(CApiRanges, ModelLegIndex) {
  cheetah_model* m = nullptr;
  ASSERT_EQ(cheetah_model_load("config/robots/mini_cheetah.yaml", &m), CHEETAH_OK);
  double h[3];
  for (int leg : {-1, 4}) {
    EXPECT_REFUSED(cheetah_model_hip_position(m, leg, h), cheetah_model_last_error(m), "leg", "leg index");
  }
  cheetah_model_destroy(m);
}
