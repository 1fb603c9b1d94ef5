// A host program that uses IPOPT itself and links libcheetahrpc.so, as a real user would.  cheetah-rpc puts
// its own LDL^T into IPOPT 3.11's process-wide MA27 slot (the HSL loader's LSL_setMA27); these tests prove
// that this reaches no IpoptApplication but cheetah-rpc's own:
//  - a host application with linear_solver=mumps, and one with IPOPT's default options (Debian's IPOPT
//    defaults to MUMPS: no HSL is compiled in), run the same before and after a cheetah_rpc handle solved:
//    IPOPT names MUMPS as its linear solver, same status, iterations and solution bit for bit;
//  - a host application with linear_solver=ma27 gets what it got before (without an HSL library: a
//    failure, never a silent success with our solver; with one: the same result from HSL's MA27).
#include <gtest/gtest.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <IpIpoptApplication.hpp>
#include <IpJournalist.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "cheetahrpc.h"
#include "test/rpc_rt/relaxed_rpc_config.h"

namespace {

using Ipopt::Index;
using Ipopt::Number;

// min (x0 - 2)^2 + (x1 - 1)^2 + x2^2  s.t.  x0^2 + x1^2 + x2^2 = 1,  x0 + x2 >= 0.2,  -5 <= x <= 5.
class HostNlp : public Ipopt::TNLP {
 public:
  std::vector<double> x;
  int iterations = -1;
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = 3;
    m = 2;
    nnz_jac = 5;
    nnz_h = 3;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = -5.0;
      xu[i] = 5.0;
    }
    gl[0] = gu[0] = 1.0;
    gl[1] = 0.2;
    gu[1] = 1e19;
    return true;
  }
  bool get_starting_point(Index, bool, Number* x0, bool, Number*, Number*, Index, bool, Number*) override {
    x0[0] = 0.5;
    x0[1] = 0.5;
    x0[2] = 0.5;
    return true;
  }
  bool eval_f(Index, const Number* v, bool, Number& f) override {
    f = (v[0] - 2) * (v[0] - 2) + (v[1] - 1) * (v[1] - 1) + v[2] * v[2];
    return true;
  }
  bool eval_grad_f(Index, const Number* v, bool, Number* g) override {
    g[0] = 2 * (v[0] - 2);
    g[1] = 2 * (v[1] - 1);
    g[2] = 2 * v[2];
    return true;
  }
  bool eval_g(Index, const Number* v, bool, Index, Number* g) override {
    g[0] = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    g[1] = v[0] + v[2];
    return true;
  }
  bool eval_jac_g(Index, const Number* v, bool, Index, Index, Index* r, Index* c, Number* val) override {
    if (!val) {
      const int rr[5] = {0, 0, 0, 1, 1}, cc[5] = {0, 1, 2, 0, 2};
      for (int k = 0; k < 5; ++k) r[k] = rr[k], c[k] = cc[k];
    } else {
      val[0] = 2 * v[0];
      val[1] = 2 * v[1];
      val[2] = 2 * v[2];
      val[3] = 1.0;
      val[4] = 1.0;
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number sigma, Index, const Number* lam, bool, Index, Index* r, Index* c,
              Number* val) override {
    if (!val) {
      for (int k = 0; k < 3; ++k) r[k] = c[k] = k;
    } else {
      for (int k = 0; k < 3; ++k) val[k] = 2 * sigma + 2 * lam[0];
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* v, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x.assign(v, v + n);
  }
};

// Everything IPOPT prints, for its banner ("... running with linear solver mumps.").
class TextJournal : public Ipopt::Journal {
 public:
  TextJournal() : Ipopt::Journal("host_text", Ipopt::J_ITERSUMMARY) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* s) override { text += s; }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* fmt, va_list ap) override {
    char buf[2048];
    vsnprintf(buf, sizeof buf, fmt, ap);
    text += buf;
  }
  void FlushBufferImpl() override {}
};

struct HostRun {
  int status = -1000;
  int iterations = -1;
  std::vector<double> x;
  std::string text;
};

// One host application: linear_solver as given ("" = IPOPT's default), nothing else but silence on stdout.
HostRun host_solve(const std::string& linear_solver) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  if (!linear_solver.empty()) app->Options()->SetStringValue("linear_solver", linear_solver);
  HostRun r;
  if (app->Initialize("") != Ipopt::Solve_Succeeded) return r;
  Ipopt::SmartPtr<TextJournal> journal = new TextJournal;
  app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal));
  Ipopt::SmartPtr<HostNlp> nlp = new HostNlp;
  r.status = static_cast<int>(app->OptimizeTNLP(Ipopt::GetRawPtr(nlp)));
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  r.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : -1;
  r.x = nlp->x;
  r.text = journal->text;
  return r;
}

bool names_mumps(const HostRun& r) { return r.text.find("running with linear solver mumps") != std::string::npos; }

std::string relaxed_config() { return relaxed_rpc_config("ipopt_host"); }

// A cheetah_rpc handle (our LDL^T) solving a standing problem.
void cheetah_solve_once(int* status, int* iterations, double* cost) {
  const std::string cfg = relaxed_config();
  ASSERT_NE(cfg.find("/tmp/"), std::string::npos);
  cheetah_rpc_options o;
  cheetah_rpc_options_default(&o);
  o.async = 0;
  o.rpc_file = cfg.c_str();
  cheetah_rpc* h = nullptr;
  char err[256];
  ASSERT_EQ(cheetah_rpc_create_ex(&o, &h, err, sizeof err), CHEETAH_OK) << err;
  cheetah_rpc_input in;
  cheetah_rpc_input_default(&in);
  ASSERT_EQ(cheetah_rpc_gait_index("stand", &in.gait), CHEETAH_OK);
  const double hip[4][2] = {{0.19, -0.049}, {0.19, 0.049}, {-0.19, -0.049}, {-0.19, 0.049}};
  for (int i = 0; i < 4; ++i) {
    in.p_foot_W[i][0] = hip[i][0];
    in.p_foot_W[i][1] = hip[i][1];
    in.leg_phase[i] = 0.5;
    in.foot_in_contact[i] = 1;
    in.f_applied_W[i][2] = 9.0 * 9.81 / 4;
  }
  cheetah_rpc_plan plan;
  EXPECT_EQ(cheetah_rpc_solve(h, &in, &plan), CHEETAH_OK) << cheetah_rpc_last_error(h);
  *status = plan.status;
  *iterations = plan.iterations;
  *cost = plan.cost;
  cheetah_rpc_destroy(h);
  std::remove(cfg.c_str());
}

void expect_same(const HostRun& before, const HostRun& after, const char* what) {
  EXPECT_EQ(after.status, before.status) << what;
  EXPECT_EQ(after.iterations, before.iterations) << what;
  ASSERT_EQ(after.x.size(), before.x.size()) << what;
  for (size_t i = 0; i < before.x.size(); ++i) EXPECT_EQ(after.x[i], before.x[i]) << what << " x[" << i << "]";
}

}  // namespace

TEST(IpoptHost, OtherApplicationsKeepTheirLinearSolverAfterCheetahSolves) {
  const HostRun mumps0 = host_solve("mumps");
  const HostRun default0 = host_solve("");
  const HostRun ma27_0 = host_solve("ma27");
  ASSERT_EQ(mumps0.status, 0) << mumps0.text;
  ASSERT_TRUE(names_mumps(mumps0)) << mumps0.text;
  ASSERT_EQ(default0.status, 0);
  ASSERT_TRUE(names_mumps(default0)) << "Debian's IPOPT default is MUMPS:\n" << default0.text;
  EXPECT_NEAR(mumps0.x[0], 2.0 / std::sqrt(5.0), 1e-6);  // on the sphere, towards (2, 1, 0)
  EXPECT_NEAR(mumps0.x[1], 1.0 / std::sqrt(5.0), 1e-6);

  int status = -1, iterations = -1;
  double cost = 0.0;
  cheetah_solve_once(&status, &iterations, &cost);
  ASSERT_EQ(status, CHEETAH_SOLVE_SUCCESS);

  const HostRun mumps1 = host_solve("mumps");
  const HostRun default1 = host_solve("");
  const HostRun ma27_1 = host_solve("ma27");
  EXPECT_TRUE(names_mumps(mumps1)) << mumps1.text;
  EXPECT_TRUE(names_mumps(default1)) << default1.text;
  expect_same(mumps0, mumps1, "linear_solver mumps");
  expect_same(default0, default1, "default options");
  if (ma27_0.status == Ipopt::Invalid_Option) {
    // No HSL library here: IPOPT refused MA27 before; after, the host must still not get a solution (it would
    // only have one if our LDL^T had become its MA27).
    EXPECT_NE(ma27_1.status, Ipopt::Solve_Succeeded) << ma27_1.text;
    EXPECT_NE(ma27_1.status, Ipopt::Solved_To_Acceptable_Level) << ma27_1.text;
  } else {
    expect_same(ma27_0, ma27_1, "linear_solver ma27 from an HSL library");
  }

  // And ours is unaffected by the host's applications: the same solve again.
  int status2 = -1, iterations2 = -1;
  double cost2 = 0.0;
  cheetah_solve_once(&status2, &iterations2, &cost2);
  EXPECT_EQ(status2, status);
  EXPECT_EQ(iterations2, iterations);
  EXPECT_EQ(cost2, cost);
}
