// The RPC C API end to end with the IPOPT solver: problems from the builder must solve.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "cheetahrpc.h"
#include "test/rpc_rt/relaxed_rpc_config.h"

namespace {

const double kHip[4][2] = {{0.19, -0.049}, {0.19, 0.049}, {-0.19, -0.049}, {-0.19, 0.049}};

cheetah_rpc_input input(const char* gait, double phi0) {
  cheetah_rpc_input in;
  cheetah_rpc_input_default(&in);
  EXPECT_EQ(cheetah_rpc_gait_index(gait, &in.gait), CHEETAH_OK);
  const double off_trot[4] = {0.0, 0.5, 0.5, 0.0};
  const bool stand = std::string(gait) == "stand";
  for (int i = 0; i < 4; ++i) {
    in.p_foot_W[i][0] = kHip[i][0];
    in.p_foot_W[i][1] = kHip[i][1];
    in.p_foot_W[i][2] = 0.0;
    in.leg_phase[i] = stand ? 0.5 : std::fmod(phi0 + off_trot[i], 1.0);
    in.foot_in_contact[i] = stand || in.leg_phase[i] <= 0.5;
    in.f_applied_W[i][2] = in.foot_in_contact[i] ? 9.0 * 9.81 / (stand ? 4 : 2) : 0.0;
  }
  return in;
}

std::string relaxed_config() { return relaxed_rpc_config("rpc_capi"); }

struct Handle {
  cheetah_rpc* h = nullptr;
  std::string config = relaxed_config();
  explicit Handle(int async) {
    cheetah_rpc_options o;
    cheetah_rpc_options_default(&o);
    o.async = async;
    o.rpc_file = config.c_str();
    char err[256];
    EXPECT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_OK) << err;
  }
  ~Handle() {
    cheetah_rpc_destroy(h);
    std::remove(config.c_str());
  }
};

}  // namespace

TEST(RpcCapi, SynchronousSolvesHoldTheWeight) {
  Handle r(0);
  ASSERT_NE(r.h, nullptr);
  cheetah_rpc_plan plan;
  for (const char* g : {"stand", "trot"}) {
    cheetah_rpc_input in = input(g, 0.1);
    if (std::string(g) == "trot") in.v_des_B[0] = 0.5;
    ASSERT_EQ(cheetah_rpc_solve(r.h, &in, &plan), CHEETAH_OK) << g << ": " << cheetah_rpc_last_error(r.h);
    EXPECT_TRUE(plan.status == CHEETAH_SOLVE_SUCCESS || plan.status == CHEETAH_SOLVE_ACCEPTABLE);
    EXPECT_EQ(cheetah_solve_status_usable(plan.status), 1);
    EXPECT_TRUE(plan.ipopt_status == 0 || plan.ipopt_status == 1) << plan.ipopt_status;  // IPOPT's own code
    EXPECT_EQ(plan.num_legs, 4);
    // The vertical impulse over the horizon matches the change of vertical momentum (the dynamics hold), and
    // swing feet push nothing.
    double impulse = 0.0, T = 0.0;
    for (int k = 0; k < plan.num_segments; ++k) {
      T += plan.dt[k];
      for (int i = 0; i < 4; ++i) {
        impulse += plan.dt[k] * plan.f_W[k][i][2];
        if (!plan.contact[k][i]) {
          EXPECT_NEAR(plan.f_W[k][i][2], 0.0, 1e-6);
        }
      }
    }
    const double momentum = 9.0 * (9.81 * T + plan.x[plan.num_segments][8] - plan.x[0][8]);
    EXPECT_NEAR(impulse, momentum, 1e-3 * momentum) << g;
    EXPECT_NEAR(impulse, 9.0 * 9.81 * T, 0.25 * 9.0 * 9.81 * T) << g;
    EXPECT_GT(plan.x[plan.num_segments][2], 0.2) << g;
  }
  cheetah_rpc_stats st;
  ASSERT_EQ(cheetah_rpc_statistics(r.h, &st), CHEETAH_OK);
  EXPECT_EQ(st.solves, 2u);
  EXPECT_EQ(st.successes, 2u);
  const cheetah_rpc_input again = input("stand", 0.0);
  EXPECT_EQ(cheetah_rpc_request(r.h, &again), CHEETAH_ERR_NOT_READY);  // no solver thread in this handle
}

TEST(RpcCapi, AsyncRequestAndPoll) {
  Handle r(1);
  ASSERT_NE(r.h, nullptr);
  cheetah_rpc_plan plan;
  int is_new = 0;
  EXPECT_EQ(cheetah_rpc_poll(r.h, &plan, &is_new), CHEETAH_ERR_NOT_READY);
  cheetah_rpc_input in = input("trot", 0.2);
  // BUSY is transient by contract (the solver thread holds the request slot for a moment, e.g. while it
  // starts): a control loop simply asks again next tick.
  cheetah_status rq = CHEETAH_ERR_BUSY;
  for (int i = 0; i < 1000 && rq == CHEETAH_ERR_BUSY; ++i) {
    rq = cheetah_rpc_request(r.h, &in);
    if (rq == CHEETAH_ERR_BUSY) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(rq, CHEETAH_OK) << cheetah_rpc_last_error(r.h);
  cheetah_status s = CHEETAH_ERR_NOT_READY;
  for (int i = 0; i < 5000 && s != CHEETAH_OK; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    s = cheetah_rpc_poll(r.h, &plan, &is_new);
  }
  ASSERT_EQ(s, CHEETAH_OK);
  EXPECT_EQ(is_new, 1);
  EXPECT_EQ(plan.id, 1u);
  EXPECT_DOUBLE_EQ(plan.t_request, in.t);
  EXPECT_GT(plan.predicted_delay_s, 0.0);
  cheetah_rpc_stats st;
  ASSERT_EQ(cheetah_rpc_statistics(r.h, &st), CHEETAH_OK);
  EXPECT_EQ(st.published, 1u);
  EXPECT_GE(st.status_count[CHEETAH_SOLVE_SUCCESS] + st.status_count[CHEETAH_SOLVE_ACCEPTABLE], 1u);
  EXPECT_EQ(st.status_count[CHEETAH_SOLVE_SUCCESS] + st.status_count[CHEETAH_SOLVE_ACCEPTABLE], st.successes);
  EXPECT_EQ(st.ipopt_status_code[0], 0);
  EXPECT_EQ(st.ipopt_status_code[st.num_ipopt_status - 1], CHEETAH_NO_IPOPT_STATUS);
  EXPECT_GE(st.ipopt_status_count[0] + st.ipopt_status_count[1], 1u);
}

TEST(RpcCapi, BadInputAndFilesAreRefusedWithAMessage) {
  Handle r(0);
  cheetah_rpc_input in = input("stand", 0.0);
  in.v_W[1] = NAN;
  cheetah_rpc_plan plan;
  EXPECT_EQ(cheetah_rpc_solve(r.h, &in, &plan), CHEETAH_ERR_NOT_FINITE);
  EXPECT_NE(std::string(cheetah_rpc_last_error(r.h)).find("input.v_W"), std::string::npos);
  in = input("stand", 0.0);
  in.gait = 99;
  EXPECT_EQ(cheetah_rpc_solve(r.h, &in, &plan), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_rpc_solve(nullptr, &in, &plan), CHEETAH_ERR_NULL_ARGUMENT);
  int idx;
  EXPECT_EQ(cheetah_rpc_gait_index("moonwalk", &idx), CHEETAH_ERR_INVALID_ARGUMENT);

  cheetah_rpc_options o;
  cheetah_rpc_options_default(&o);
  o.rpc_file = "config/rpc/missing.yaml";
  cheetah_rpc* h = reinterpret_cast<cheetah_rpc*>(0x1);
  char err[256];
  EXPECT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_ERR_FILE);
  EXPECT_EQ(h, nullptr);
  EXPECT_NE(std::string(err).find("missing.yaml"), std::string::npos);
  o.rpc_file = "config/robots/mini_cheetah.yaml";  // a YAML file, but not an RPC config
  EXPECT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_ERR_PARSE);
  EXPECT_NE(std::string(err).find("horizon"), std::string::npos) << err;
  cheetah_rpc_destroy(nullptr);
}

// The heuristics option (thesis Table 4.1 / App. C): NULL keeps the file's list (all on), "all" is the same,
// "none" (the base case 4.20) changes the plan of a trot at speed, and a bad list is refused naming the valid names.
TEST(RpcCapi, HeuristicsOptionSwitchesTheReferences) {
  cheetah_rpc_options o;
  cheetah_rpc_options_default(&o);
  EXPECT_EQ(o.heuristics, nullptr);
  const std::string config = relaxed_config();
  o.rpc_file = config.c_str();
  o.async = 0;
  cheetah_rpc_input in = input("trot", 0.1);
  in.v_des_B[0] = 1.0;
  in.v_W[0] = 0.8;
  in.yaw_rate_des = 0.5;
  auto plan_with = [&](const char* heuristics, cheetah_rpc_plan* plan) {
    o.heuristics = heuristics;
    cheetah_rpc* h = nullptr;
    char err[512];
    ASSERT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_OK) << err;
    EXPECT_EQ(cheetah_rpc_solve(h, &in, plan), CHEETAH_OK) << cheetah_rpc_last_error(h);
    cheetah_rpc_destroy(h);
  };
  static cheetah_rpc_plan by_file, all, none, one;
  plan_with(nullptr, &by_file);
  plan_with("all", &all);
  plan_with("none", &none);
  plan_with("translational_stepping", &one);
  auto same = [](const cheetah_rpc_plan& a, const cheetah_rpc_plan& b) {
    if (a.num_segments != b.num_segments) return false;
    for (int k = 0; k < a.num_segments; ++k)
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j)
          if (a.r_W[k][i][j] != b.r_W[k][i][j] || a.f_W[k][i][j] != b.f_W[k][i][j]) return false;
    return true;
  };
  EXPECT_TRUE(same(by_file, all));
  EXPECT_FALSE(same(all, none));
  EXPECT_FALSE(same(none, one));
  EXPECT_FALSE(same(all, one));

  cheetah_rpc* h = reinterpret_cast<cheetah_rpc*>(0x1);
  char err[512];
  for (const char* bad : {"bogus", "", "none,capture_point", "capture_point,,height_compensation"}) {
    o.heuristics = bad;
    EXPECT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_ERR_INVALID_ARGUMENT) << bad;
    EXPECT_EQ(h, nullptr);
    EXPECT_NE(std::string(err).find("options.heuristics: "), std::string::npos) << err;
    EXPECT_NE(std::string(err).find("(valid: none, all, translational_stepping, in_place_turning, high_speed_turning, "
                                    "capture_point, orientation_compensation, periodic_orientation, "
                                    "height_compensation)"),
              std::string::npos)
        << err;
  }
  std::remove(config.c_str());
}

// The instance solve's error paths (its results against rpc-bench are checked by test/python/test_py_package.py).
TEST(RpcCapi, InstanceFileErrorsNameTheFileAndKey) {
  cheetah_rpc_plan plan;
  char err[256];
  EXPECT_EQ(cheetah_rpc_solve_instance_file("no/such/instance.json", &plan, err, sizeof err), CHEETAH_ERR_FILE);
  EXPECT_NE(std::string(err).find("no/such/instance.json"), std::string::npos) << err;
  const std::string path = ::testing::TempDir() + "capi_bad_instance.json";
  std::ofstream(path) << "{\"format\":\"cheetah-rpc-instance-1\",\"name\":\"x\",\"num_legs\":4}";
  EXPECT_EQ(cheetah_rpc_solve_instance_file(path.c_str(), &plan, err, sizeof err), CHEETAH_ERR_PARSE);
  EXPECT_NE(std::string(err).find(path), std::string::npos) << err;
  EXPECT_NE(std::string(err).find("dt"), std::string::npos) << err;
  std::remove(path.c_str());
  EXPECT_EQ(cheetah_rpc_solve_instance_file(nullptr, &plan, err, sizeof err), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_rpc_solve_instance_file(path.c_str(), nullptr, nullptr, 0), CHEETAH_ERR_NULL_ARGUMENT);
}

TEST(RpcCapi, SolveStatusNamesAndUsability) {
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_SUCCESS), "success");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_ACCEPTABLE), "acceptable");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_MAX_ITERATIONS), "max_iterations");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_TIME_LIMIT), "time_limit");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_INFEASIBLE), "infeasible");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_NUMERICAL), "numerical");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_INVALID_INPUT), "invalid_input");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_INTERNAL_ERROR), "internal_error");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_NOT_SOLVED), "not_solved");
  EXPECT_STREQ(cheetah_solve_status_name(-1), "unknown");
  EXPECT_STREQ(cheetah_solve_status_name(CHEETAH_SOLVE_STATUS_COUNT), "unknown");
  for (int s = -1; s <= CHEETAH_SOLVE_STATUS_COUNT; ++s)
    EXPECT_EQ(cheetah_solve_status_usable(s), s == CHEETAH_SOLVE_SUCCESS || s == CHEETAH_SOLVE_ACCEPTABLE) << s;
}

// A solve that cannot succeed (one iteration allowed) reports the library's status, IPOPT's code as the detail,
// and a message naming both; it is counted by both.
TEST(RpcCapi, AFailedSolveNamesItsStatus) {
  const std::string path = relaxed_config();
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const size_t k = text.find("max_iterations:");
    ASSERT_NE(k, std::string::npos);
    const size_t e = text.find_first_of("#\n", k);
    text.replace(k, e - k, "max_iterations: 1 ");
    std::ofstream(path) << text;
  }
  cheetah_rpc_options o;
  cheetah_rpc_options_default(&o);
  o.async = 0;
  o.rpc_file = path.c_str();
  cheetah_rpc* h = nullptr;
  char err[256];
  ASSERT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_OK) << err;
  cheetah_rpc_input in = input("trot", 0.1);
  in.v_des_B[0] = 1.0;
  cheetah_rpc_plan plan;
  EXPECT_EQ(cheetah_rpc_solve(h, &in, &plan), CHEETAH_ERR_SOLVER);
  EXPECT_EQ(plan.status, CHEETAH_SOLVE_MAX_ITERATIONS);
  EXPECT_EQ(plan.ipopt_status, -1);  // Maximum_Iterations_Exceeded
  EXPECT_NE(std::string(cheetah_rpc_last_error(h)).find("max_iterations"), std::string::npos)
      << cheetah_rpc_last_error(h);
  EXPECT_NE(std::string(cheetah_rpc_last_error(h)).find("Maximum_Iterations_Exceeded"), std::string::npos);
  cheetah_rpc_stats st;
  ASSERT_EQ(cheetah_rpc_statistics(h, &st), CHEETAH_OK);
  EXPECT_EQ(st.failures, 1u);
  EXPECT_EQ(st.status_count[CHEETAH_SOLVE_MAX_ITERATIONS], 1u);
  for (int i = 0; i < st.num_ipopt_status; ++i)
    EXPECT_EQ(st.ipopt_status_count[i], st.ipopt_status_code[i] == -1 ? 1u : 0u) << st.ipopt_status_code[i];
  cheetah_rpc_destroy(h);
  std::remove(path.c_str());
}
