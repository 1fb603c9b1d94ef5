#include "rpc/ipopt_adapter.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpJournalist.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>

#include "rpc/kkt_ma27.h"
#include "rpc/rpc_nlp.h"

namespace cheetah::rpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Collects IPOPT's text while the derivative checker runs, to read its verdict.
class CaptureJournal : public Ipopt::Journal {
 public:
  CaptureJournal() : Ipopt::Journal("rpc_capture", Ipopt::J_ITERSUMMARY) {}
  std::string text;
  bool enabled = false;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    if (enabled) text += str;
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* fmt, va_list ap) override {
    if (!enabled) return;
    char buf[1024];
    vsnprintf(buf, sizeof buf, fmt, ap);
    text += buf;
  }
  void FlushBufferImpl() override {}
};

class RpcTnlp : public Ipopt::TNLP {
 public:
  const RpcNlp* nlp = nullptr;
  const double* x_init = nullptr;
  bool use_multipliers = false;
  std::vector<double> x, z_l, z_u, lambda;  // last solution (and warm-start multipliers)
  double obj = 0.0;
  int iterations = 0;
  // Wall-clock limit of one solve, checked after every iteration (IPOPT's own max_cpu_time does not restart
  // on ReOptimizeTNLP in 3.11, and a real-time budget is wall time anyway).
  std::chrono::steady_clock::time_point deadline;
  bool deadline_hit = false;

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (std::chrono::steady_clock::now() > deadline) {
      deadline_hit = true;
      return false;
    }
    return true;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = nlp->n();
    m = nlp->m();
    nnz_jac = nlp->nnz_jacobian();
    nnz_h = nlp->nnz_hessian();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    nlp->bounds(xl, xu, gl, gu);
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x0, bool init_z, Number* zl, Number* zu, Index m,
                          bool init_lambda, Number* lam) override {
    if (init_x) std::copy(x_init, x_init + n, x0);
    if (init_z) {
      if (!use_multipliers || static_cast<Index>(z_l.size()) != n) return false;
      std::copy(z_l.begin(), z_l.end(), zl);
      std::copy(z_u.begin(), z_u.end(), zu);
    }
    if (init_lambda) {
      if (!use_multipliers || static_cast<Index>(lambda.size()) != m) return false;
      std::copy(lambda.begin(), lambda.end(), lam);
    }
    return true;
  }
  bool eval_f(Index, const Number* xv, bool, Number& f) override {
    f = nlp->objective(xv);
    return true;
  }
  bool eval_grad_f(Index, const Number* xv, bool, Number* g) override {
    nlp->gradient(xv, g);
    return true;
  }
  bool eval_g(Index, const Number* xv, bool, Index, Number* g) override {
    nlp->constraints(xv, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* xv, bool, Index, Index, Index* irow, Index* jcol, Number* v) override {
    if (v == nullptr)
      nlp->jacobian_structure(irow, jcol);
    else
      nlp->jacobian_values(xv, v);
    return true;
  }
  bool eval_h(Index, const Number* xv, bool, Number sigma, Index, const Number* lam, bool, Index, Index* irow,
              Index* jcol, Number* v) override {
    if (v == nullptr)
      nlp->hessian_structure(irow, jcol);
    else
      nlp->hessian_values(xv, sigma, lam, v);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* xv, const Number* zl, const Number* zu,
                         Index m, const Number*, const Number* lam, Number f, const Ipopt::IpoptData* data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x.assign(xv, xv + n);
    z_l.assign(zl, zl + n);
    z_u.assign(zu, zu + n);
    lambda.assign(lam, lam + m);
    obj = f;
    iterations = data ? data->iter_count() : 0;
  }
};

}  // namespace

struct IpoptRunner::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<RpcTnlp> tnlp;
  Ipopt::SmartPtr<CaptureJournal> journal;
  RpcSolverOptions options;
  bool initialized = false;
  bool has_run = false;
};

IpoptRunner::IpoptRunner(const RpcSolverOptions& options) : impl_(new Impl) {
  impl_->options = options;
  impl_->app = IpoptApplicationFactory();
  impl_->tnlp = new RpcTnlp;
  impl_->journal = new CaptureJournal;
  auto opt = impl_->app->Options();
  opt->SetIntegerValue("print_level", options.print_level);
  opt->SetStringValue("sb", "yes");
  opt->SetStringValue("hessian_approximation", "exact");
  opt->SetIntegerValue("max_iter", options.max_iterations);
  opt->SetNumericValue("max_cpu_time", 1e6);  // enforced in intermediate_callback as wall time
  opt->SetNumericValue("tol", options.tol);
  opt->SetNumericValue("acceptable_tol", std::max(options.tol, 1e-4));
  opt->SetIntegerValue("acceptable_iter", 5);
  opt->SetStringValue("mu_strategy", "adaptive");
  opt->SetStringValue("fixed_variable_treatment", "make_parameter");
  if (options.linear_solver == "mumps") {
    opt->SetStringValue("linear_solver", "mumps");
    // Cheaper KKT factorizations for this small, well-scaled problem: AMD ordering, no MUMPS scaling (each
    // about 20% of the solve time here).
    opt->SetIntegerValue("mumps_pivot_order", 0);
    opt->SetIntegerValue("mumps_scaling", 0);
  } else {
    // Our sparse LDL^T through IPOPT's MA27 interface (kkt_ma27.h); it has no use for MC19 scaling.
    install_ldl_as_ma27();
    opt->SetStringValue("linear_solver", "ma27");
    opt->SetStringValue("linear_system_scaling", "none");
  }
  // A small bound push keeps a good initial point where it is.
  opt->SetNumericValue("bound_push", 1e-4);
  opt->SetNumericValue("bound_frac", 1e-4);
  // All constraints are linear except the dynamics' torque rows and the kinematic cones.
  if (options.derivative_check) {
    opt->SetStringValue("derivative_test", "second-order");
    opt->SetNumericValue("derivative_test_tol", 1e-4);
    opt->SetNumericValue("derivative_test_perturbation", 1e-7);
    opt->SetNumericValue("point_perturbation_radius", 0.0);
  }
}

IpoptRunner::~IpoptRunner() = default;

const std::vector<double>& IpoptRunner::x() const { return impl_->tnlp->x; }

bool IpoptRunner::run(const RpcNlp& nlp, const double* x_init, bool same_structure, bool reuse_multipliers,
                      bool primal_warm, IpoptRunResult* result, std::string* error) {
  Impl& s = *impl_;
  if (!s.initialized) {
    if (s.app->Initialize("") != Ipopt::Solve_Succeeded) {
      *error = "IPOPT failed to initialise";
      return false;
    }
    if (s.options.derivative_check) s.app->Jnlst()->AddJournal(Ipopt::GetRawPtr(s.journal));
    s.initialized = true;
  }
  const bool warm = reuse_multipliers && static_cast<int>(s.tnlp->lambda.size()) == nlp.m() &&
                    static_cast<int>(s.tnlp->z_l.size()) == nlp.n();
  auto opt = s.app->Options();
  opt->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  if (warm) {
    opt->SetNumericValue("warm_start_bound_push", 1e-6);
    opt->SetNumericValue("warm_start_mult_bound_push", 1e-6);
    opt->SetNumericValue("mu_init", 1e-4);
    opt->SetStringValue("bound_mult_init_method", "constant");
  } else if (primal_warm) {
    // A primal point from the shifted previous solution is close to the optimum: a small barrier parameter,
    // bound multipliers on its central path; 9% fewer instructions in rpc-bench --closed-loop.
    opt->SetNumericValue("mu_init", 1e-3);
    opt->SetStringValue("bound_mult_init_method", "mu-based");
  } else {
    // Cold start from the references: bound multipliers on the central path too (z = mu / slack); a third
    // fewer instructions over the rpc-bench instances than mu = 0.1, z = 1 (callgrind).
    opt->SetNumericValue("mu_init", 1e-2);
    opt->SetStringValue("bound_mult_init_method", "mu-based");
  }
  s.tnlp->nlp = &nlp;
  s.tnlp->x_init = x_init;
  s.tnlp->use_multipliers = warm;
  s.tnlp->iterations = 0;
  s.tnlp->deadline_hit = false;
  s.tnlp->deadline = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(s.options.max_cpu_time_s));
  s.journal->text.clear();
  s.journal->enabled = s.options.derivative_check;
  // The same TNLP object and sparsity as the last run: IPOPT keeps its algorithm objects and MUMPS'
  // symbolic analysis.
  const bool reopt = same_structure && s.has_run;
  const Ipopt::ApplicationReturnStatus st =
      reopt ? s.app->ReOptimizeTNLP(Ipopt::GetRawPtr(s.tnlp)) : s.app->OptimizeTNLP(Ipopt::GetRawPtr(s.tnlp));
  s.has_run = true;
  s.journal->enabled = false;
  // A stop at the time limit is reported as IPOPT's Maximum_CpuTime_Exceeded.
  result->status = s.tnlp->deadline_hit && st == Ipopt::User_Requested_Stop
                       ? static_cast<int>(Ipopt::Maximum_CpuTime_Exceeded)
                       : static_cast<int>(st);
  result->iterations = s.tnlp->iterations;
  result->cost = s.tnlp->obj;
  result->derivative_error = s.options.derivative_check &&
                             s.journal->text.find("No errors detected by derivative checker") == std::string::npos;
  if (static_cast<int>(s.tnlp->x.size()) != nlp.n()) {
    // IPOPT stopped before a solution was reported (e.g. invalid problem definition).
    s.tnlp->x.assign(x_init, x_init + nlp.n());
    s.tnlp->lambda.clear();
    s.tnlp->z_l.clear();
    s.tnlp->z_u.clear();
  }
  return true;
}

}  // namespace cheetah::rpc
