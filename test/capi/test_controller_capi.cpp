// The controller's C API (cheetahrpc/controller.h) through the shared library only: options and file
// errors, command validation, the step's input checks (damping written on every refusal, never a NaN), the
// safety layer seen through the status, and no heap allocation on the ticking thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include "cheetahrpc.h"

// Heap allocations made on a thread that counts them (the test thread while ticking; the solver thread
// and everything else are not counted).
namespace {
thread_local bool g_counting = false;
thread_local long g_allocations = 0;
}  // namespace
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

struct Controller {
  cheetah_controller* c = nullptr;
  cheetah_sensors s;
  cheetah_joint_commands out;
  explicit Controller(int solver_mode = CHEETAH_SOLVER_THREADED) {
    cheetah_controller_options o;
    cheetah_controller_options_default(&o);
    o.solver_mode = solver_mode;
    char err[256];
    EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_OK) << err;
    cheetah_sensors_default(&s);
    for (int l = 0; l < 4; ++l) {
      s.q[3 * l + 1] = -0.8;
      s.q[3 * l + 2] = 1.68;
    }
  }
  ~Controller() { cheetah_controller_destroy(c); }
  cheetah_status step() {
    const cheetah_status st = cheetah_controller_step(c, &s, &out);
    s.t += 0.001;
    return st;
  }
  cheetah_controller_status status() {
    cheetah_controller_status st;
    EXPECT_EQ(cheetah_controller_get_status(c, &st), CHEETAH_OK);
    return st;
  }
  bool damping() const {
    for (int j = 0; j < 12; ++j)
      if (out.kp[j] != 0.0 || out.kd[j] <= 0.0 || out.tau_ff[j] != 0.0 || !std::isfinite(out.q_des[j])) return false;
    return out.num_joints == 12;
  }
  void set_mode(int mode, const char* gait = "stand") {
    cheetah_command cmd;
    cheetah_command_default(&cmd);
    ASSERT_EQ(cheetah_rpc_gait_index(gait, &cmd.gait), CHEETAH_OK);
    cmd.mode = mode;
    ASSERT_EQ(cheetah_controller_set_command(c, &cmd), CHEETAH_OK) << cheetah_controller_last_error(c);
  }
};

TEST(ControllerCapi, OptionsAndFileErrors) {
  cheetah_controller_options o;
  ASSERT_EQ(cheetah_controller_options_default(&o), CHEETAH_OK);
  EXPECT_EQ(o.solver_mode, CHEETAH_SOLVER_THREADED);
  EXPECT_LT(o.forced_latency_s, 0.0);
  EXPECT_DOUBLE_EQ(o.model_scale, 1.0);
  EXPECT_DOUBLE_EQ(o.leg_silent_s, 0.02);
  EXPECT_DOUBLE_EQ(o.imu_timeout_s, 0.05);
  cheetah_controller* c = reinterpret_cast<cheetah_controller*>(1);
  char err[256];
  o.solver_mode = 7;
  EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(c, nullptr);
  EXPECT_NE(std::strstr(err, "solver_mode"), nullptr) << err;
  cheetah_controller_options_default(&o);
  o.forced_latency_s = std::nan("");
  EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_ERR_NOT_FINITE);
  cheetah_controller_options_default(&o);
  o.leg_silent_s = 0.08;
  EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_ERR_INVALID_ARGUMENT);
  cheetah_controller_options_default(&o);
  o.robot_file = "/nonexistent/robot.yaml";
  EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_ERR_FILE);
  EXPECT_NE(std::strstr(err, "/nonexistent/robot.yaml"), nullptr) << err;
  cheetah_controller_options_default(&o);
  o.controller_file = "config/robots/mini_cheetah.yaml";  // not a controller file
  EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_ERR_PARSE) << err;
  EXPECT_EQ(cheetah_controller_create(nullptr, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  cheetah_controller_destroy(nullptr);
}

TEST(ControllerCapi, HeuristicsOption) {
  cheetah_controller_options o;
  ASSERT_EQ(cheetah_controller_options_default(&o), CHEETAH_OK);
  EXPECT_EQ(o.heuristics, nullptr);  // the heuristics file's own list
  o.solver_mode = CHEETAH_SOLVER_SIMULATED_LATENCY;
  cheetah_controller* c = nullptr;
  char err[512];
  for (const char* good : {"none", "all", "capture_point,height_compensation"}) {
    o.heuristics = good;
    EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_OK) << good << ": " << err;
    cheetah_controller_destroy(c);
    c = nullptr;
  }
  o.heuristics = "capture_pont";
  c = reinterpret_cast<cheetah_controller*>(1);
  EXPECT_EQ(cheetah_controller_create_ex(&o, &c, err, sizeof err), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(c, nullptr);
  EXPECT_NE(std::strstr(err, "options.heuristics: unknown heuristic 'capture_pont' (valid: none, all, "), nullptr)
      << err;
}

TEST(ControllerCapi, CommandValidationKeepsTheOldCommand) {
  Controller k;
  cheetah_command cmd;
  cheetah_command_default(&cmd);
  EXPECT_EQ(cmd.gait, -1);
  cmd.mode = CHEETAH_MODE_STAND_UP;
  ASSERT_EQ(cheetah_controller_set_command(k.c, &cmd), CHEETAH_OK);
  cheetah_command bad = cmd;
  bad.v_des_B[0] = std::nan("");
  EXPECT_EQ(cheetah_controller_set_command(k.c, &bad), CHEETAH_ERR_NOT_FINITE);
  EXPECT_NE(std::strstr(cheetah_controller_last_error(k.c), "v_des_B"), nullptr);
  bad = cmd;
  bad.mode = 9;
  EXPECT_EQ(cheetah_controller_set_command(k.c, &bad), CHEETAH_ERR_INVALID_ARGUMENT);
  bad = cmd;
  bad.gait = 99;
  EXPECT_EQ(cheetah_controller_set_command(k.c, &bad), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_controller_set_mode(k.c, -1), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_controller_set_command(k.c, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  // The stand-up command is still the one in force.
  for (int i = 0; i < 10; ++i) ASSERT_EQ(k.step(), CHEETAH_OK);
  EXPECT_EQ(k.status().mode, CHEETAH_MODE_STAND_UP);
  EXPECT_GE(k.status().gait, 0);
  EXPECT_EQ(cheetah_controller_set_mode(k.c, CHEETAH_MODE_PASSIVE), CHEETAH_OK);
  k.step();
  EXPECT_EQ(k.status().mode, CHEETAH_MODE_PASSIVE);
}

TEST(ControllerCapi, StepRefusalsWriteDamping) {
  Controller k;
  k.set_mode(CHEETAH_MODE_STAND_UP);
  for (int i = 0; i < 20; ++i) ASSERT_EQ(k.step(), CHEETAH_OK) << cheetah_controller_last_error(k.c);
  ASSERT_GT(k.out.kp[1], 0.0);
  EXPECT_EQ(cheetah_controller_step(k.c, nullptr, &k.out), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_TRUE(k.damping());
  k.s.num_legs = 3;
  EXPECT_EQ(k.step(), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(k.damping());
  k.s.num_legs = 4;
  k.s.gyro_B[1] = INFINITY;
  EXPECT_EQ(k.step(), CHEETAH_ERR_NOT_FINITE);
  EXPECT_TRUE(k.damping());
  EXPECT_EQ(k.status().mode, CHEETAH_MODE_DAMPING);
  EXPECT_GE(k.status().nonfinite_inputs, 1u);
  k.s.gyro_B[1] = 0.0;
  k.s.quat_WB[0] = 3.0;
  EXPECT_EQ(k.step(), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(k.damping());
  k.s.quat_WB[0] = 1.0;
  k.s.t -= 0.01;
  EXPECT_EQ(k.step(), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(cheetah_controller_last_error(k.c), "back in time"), nullptr);
  EXPECT_TRUE(k.damping());
  k.s.t += 0.02;
  k.set_mode(CHEETAH_MODE_STAND);
  EXPECT_EQ(k.step(), CHEETAH_OK);
  EXPECT_EQ(k.status().mode, CHEETAH_MODE_DAMPING) << "damping until an explicit stand-up";
  EXPECT_EQ(std::string(cheetah_controller_last_error(k.c)), "");
  cheetah_rpc_plan plan;
  EXPECT_EQ(cheetah_controller_get_plan(k.c, &plan), CHEETAH_ERR_NOT_READY);
  cheetah_estimate est;
  EXPECT_EQ(cheetah_controller_get_estimate(k.c, &est), CHEETAH_OK);
  EXPECT_TRUE(std::isfinite(est.p_W[2]));
}

TEST(ControllerCapi, SafetyLayerThroughTheStatus) {
  Controller k;
  k.set_mode(CHEETAH_MODE_STAND_UP);
  k.s.leg_valid[3] = 0;  // leg BL never heard: not started, passive, the controller not stepped
  for (int i = 0; i < 10; ++i) ASSERT_EQ(k.step(), CHEETAH_OK);
  for (int j = 0; j < 12; ++j) EXPECT_TRUE(k.out.kp[j] == 0.0 && k.out.kd[j] == 0.0);
  EXPECT_EQ(k.status().ticks, 0u);
  k.s.leg_valid[3] = 1;
  for (int i = 0; i < 50; ++i) ASSERT_EQ(k.step(), CHEETAH_OK);
  EXPECT_EQ(k.status().mode, CHEETAH_MODE_STAND_UP);
  // The IMU goes silent: damping after imu_timeout_s.
  k.s.imu_valid = 0;
  int ticks = 0;
  while (k.status().mode != CHEETAH_MODE_DAMPING && ticks < 200) {
    k.step();
    ++ticks;
  }
  EXPECT_GE(ticks, 50);
  EXPECT_LE(ticks, 52);
  const cheetah_controller_status st = k.status();
  EXPECT_EQ(st.safety_holds, 2u);
  EXPECT_NE(std::strstr(st.message, "IMU silent"), nullptr) << st.message;
  EXPECT_TRUE(k.damping());
}

// The adaptation's values (shipped files: every law off, so the heuristics file's values; the Mini Cheetah's
// orientation compensation a1 = (-0.05, 0.02), translational stepping a1 = 0.125 s).
TEST(ControllerCapi, AdaptationReportsTheParametersInForce) {
  Controller k;
  cheetah_controller_adaptation a;
  EXPECT_EQ(cheetah_controller_get_adaptation(nullptr, &a), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_controller_get_adaptation(k.c, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  ASSERT_EQ(cheetah_controller_get_adaptation(k.c, &a), CHEETAH_OK);
  EXPECT_EQ(a.pitch, 0);
  EXPECT_EQ(a.stepping, 0);
  EXPECT_DOUBLE_EQ(a.pitch_a1, 0.02);
  EXPECT_DOUBLE_EQ(a.pitch_a0, 0.0);
  EXPECT_DOUBLE_EQ(a.step_a1[0], 0.125);
  EXPECT_DOUBLE_EQ(a.step_a1[1], 0.125);
  EXPECT_EQ(a.cycles, 0u);
}

TEST(ControllerCapi, TickAllocatesNothingOnTheCallersThread) {
  Controller k;  // threaded: the solver allocates on its own thread
  k.set_mode(CHEETAH_MODE_STAND_UP);
  for (int i = 0; i < 1100; ++i) k.step();
  k.set_mode(CHEETAH_MODE_STAND);
  for (int i = 0; i < 300; ++i) k.step();
  ASSERT_EQ(k.status().mode, CHEETAH_MODE_STAND);
  cheetah_controller_status st;
  cheetah_command cmd;
  cheetah_command_default(&cmd);
  cmd.mode = CHEETAH_MODE_STAND;
  cmd.gait = 0;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 500; ++i) {
    cheetah_controller_set_command(k.c, &cmd);
    k.step();
    cheetah_controller_get_status(k.c, &st);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0) << "heap allocations in 500 ticks";
  g_counting = true;
  k.s.accel_B[0] = std::nan("");  // the refusal path too
  k.step();
  g_counting = false;
  EXPECT_EQ(g_allocations, 0) << "heap allocations in the refusal";
  EXPECT_TRUE(k.damping());
}

}  // namespace
