#include "rpc/ipopt_adapter.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpJournalist.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop
#include <HSLLoader.h>
#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>

#include "rpc/kkt_ma27.h"
#include "rpc/rpc_nlp.h"

namespace cheetah::rpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// ---- Our LDL^T as IPOPT's MA27, inside our own applications only ----
//
// IPOPT 3.11 as Debian ships it has no per-application way to plug in a linear solver: the algorithm builder
// and the TSymLinearSolver / SparseSymLinearSolverInterface headers are not installed, and the only entry is
// the HSL loader's process-wide MA27 function pointers (LSL_setMA27).  So the pointers we install are
// dispatchers: a call made by the thread while it runs one of our IpoptApplications (Ma27Scope, set in
// IpoptRunner::run) goes to our LDL^T; any other call, i.e. another IpoptApplication in the same process set to
// "linear_solver ma27", goes to the HSL library IPOPT itself would have loaded (LSL_HSLLibraryName(),
// libhsl.so), opened here on the first such call.  Without that library the foreign call fails (INFO(1) < 0,
// a message on stderr once), as it would have failed in IPOPT without us (Invalid_Option, "MA27 not
// available") -- it never silently gets our solver.  Applications with any other linear solver (Debian's
// default is MUMPS) never reach these pointers.
thread_local int t_ma27_scope = 0;
std::atomic<uint64_t> g_ma27_ours{0}, g_ma27_forwarded{0}, g_ma27_refused{0};

struct HslMa27 {
  ma27ad_t ad = nullptr;
  ma27bd_t bd = nullptr;
  ma27cd_t cd = nullptr;
  ma27id_t id = nullptr;
  bool ok = false;
};

void* find_symbol(void* lib, const char* name) {
  std::string n = name;
  if (void* f = dlsym(lib, (n + "_").c_str())) return f;  // the Fortran name
  return dlsym(lib, n.c_str());
}

const HslMa27& hsl_ma27() {
  static const HslMa27 hsl = [] {
    HslMa27 h;
    const char* name = LSL_HSLLibraryName();
    void* lib = dlopen(name ? name : "libhsl.so", RTLD_NOW | RTLD_LOCAL);
    if (lib) {
      h.ad = reinterpret_cast<ma27ad_t>(find_symbol(lib, "ma27ad"));
      h.bd = reinterpret_cast<ma27bd_t>(find_symbol(lib, "ma27bd"));
      h.cd = reinterpret_cast<ma27cd_t>(find_symbol(lib, "ma27cd"));
      h.id = reinterpret_cast<ma27id_t>(find_symbol(lib, "ma27id"));
      h.ok = h.ad && h.bd && h.cd && h.id;
    }
    if (!h.ok)
      std::fprintf(stderr,
                   "cheetah-rpc: an IpoptApplication outside cheetah-rpc asked for linear_solver ma27, but no HSL "
                   "library (%s) provides MA27; its solve fails (cheetah-rpc's own LDL^T serves only "
                   "cheetah-rpc's solver)\n",
                   name ? name : "libhsl.so");
    return h;
  }();
  return hsl;
}

void dispatch_ma27id(ipfint* icntl, double* cntl) {
  if (t_ma27_scope > 0) return cheetah_ldl_ma27id(icntl, cntl);
  const HslMa27& h = hsl_ma27();
  if (h.ok) return h.id(icntl, cntl);
  cheetah_ldl_ma27id(icntl, cntl);  // control defaults only; the analysis below refuses
}

void dispatch_ma27ad(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint* iw, ipfint* liw,
                     ipfint* ikeep, ipfint* iw1, ipfint* nsteps, ipfint* iflag, ipfint* icntl, double* cntl,
                     ipfint* info, double* ops) {
  if (t_ma27_scope > 0) return cheetah_ldl_ma27ad(n, nz, irn, icn, iw, liw, ikeep, iw1, nsteps, iflag, icntl, cntl, info, ops);
  const HslMa27& h = hsl_ma27();
  if (h.ok) {
    ++g_ma27_forwarded;
    return h.ad(n, nz, irn, icn, iw, liw, ikeep, iw1, nsteps, iflag, icntl, cntl, info, ops);
  }
  ++g_ma27_refused;
  info[0] = -1;  // a hard error (not -3/-4, which ask for more memory and a retry)
  info[1] = 0;
}

void dispatch_ma27bd(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, double* a, ipfint* la, ipfint* iw,
                     ipfint* liw, ipfint* ikeep, ipfint* nsteps, ipfint* maxfrt, ipfint* iw1, ipfint* icntl,
                     double* cntl, ipfint* info) {
  if (t_ma27_scope > 0) {
    ++g_ma27_ours;
    return cheetah_ldl_ma27bd(n, nz, irn, icn, a, la, iw, liw, ikeep, nsteps, maxfrt, iw1, icntl, cntl, info);
  }
  const HslMa27& h = hsl_ma27();
  if (h.ok) {
    ++g_ma27_forwarded;
    return h.bd(n, nz, irn, icn, a, la, iw, liw, ikeep, nsteps, maxfrt, iw1, icntl, cntl, info);
  }
  ++g_ma27_refused;
  info[0] = -1;
  info[1] = 0;
}

void dispatch_ma27cd(ipfint* n, double* a, ipfint* la, ipfint* iw, ipfint* liw, double* w, ipfint* maxfrt,
                     double* rhs, ipfint* iw1, ipfint* nsteps, ipfint* icntl, double* cntl) {
  if (t_ma27_scope > 0) return cheetah_ldl_ma27cd(n, a, la, iw, liw, w, maxfrt, rhs, iw1, nsteps, icntl, cntl);
  const HslMa27& h = hsl_ma27();
  if (h.ok) return h.cd(n, a, la, iw, liw, w, maxfrt, rhs, iw1, nsteps, icntl, cntl);
  ++g_ma27_refused;
  std::fill(rhs, rhs + std::max(0, *n), std::numeric_limits<double>::quiet_NaN());  // no factorization exists
}

static_assert(sizeof(ipfint) == sizeof(int), "MA27's integers are C ints here");

void install_ma27_dispatch() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&dispatch_ma27ad, &dispatch_ma27bd, &dispatch_ma27cd, &dispatch_ma27id); });
}

// While alive, this thread's MA27 calls are ours (nests).
struct Ma27Scope {
  explicit Ma27Scope(bool on) : on_(on) { if (on_) ++t_ma27_scope; }
  ~Ma27Scope() { if (on_) --t_ma27_scope; }
  Ma27Scope(const Ma27Scope&) = delete;
  Ma27Scope& operator=(const Ma27Scope&) = delete;
 private:
  bool on_;
};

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

SolveStatus solve_status_from_ipopt(int ipopt_status) {
  if (ipopt_status == -5) return SolveStatus::kTimeLimit;  // IPOPT >= 3.14's Maximum_WallTime_Exceeded
  switch (static_cast<Ipopt::ApplicationReturnStatus>(ipopt_status)) {
    case Ipopt::Solve_Succeeded: return SolveStatus::kSuccess;
    case Ipopt::Solved_To_Acceptable_Level: return SolveStatus::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded: return SolveStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolveStatus::kTimeLimit;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed: return SolveStatus::kInfeasible;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Diverging_Iterates:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected: return SolveStatus::kNumerical;
    // A feasible point of a square problem is not an optimum (the RPC is never square).
    case Ipopt::Feasible_Point_Found: return SolveStatus::kNumerical;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition: return SolveStatus::kInvalidInput;
    // A user stop other than our deadline, a refused option (e.g. a linear solver that is not available),
    // exceptions, memory.
    case Ipopt::User_Requested_Stop:
    case Ipopt::Invalid_Option:
    case Ipopt::Unrecoverable_Exception:
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Insufficient_Memory:
    case Ipopt::Internal_Error: return SolveStatus::kInternalError;
  }
  return SolveStatus::kInternalError;  // a code this IPOPT does not define
}

const char* ipopt_status_name(int ipopt_status) {
  switch (ipopt_status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case -5: return "Maximum_WallTime_Exceeded";  // IPOPT >= 3.14
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
    default: return "Other";
  }
}

struct IpoptRunner::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<RpcTnlp> tnlp;
  Ipopt::SmartPtr<CaptureJournal> journal;
  RpcSolverOptions options;
  bool initialized = false;
  bool has_run = false;
  bool our_ldl = false;  // linear_solver ma27 = our LDL^T through the dispatch above
};

Ma27HookCounts ma27_hook_counts() {
  Ma27HookCounts c;
  c.ours = g_ma27_ours.load();
  c.forwarded = g_ma27_forwarded.load();
  c.refused = g_ma27_refused.load();
  return c;
}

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
    install_ma27_dispatch();
    impl_->our_ldl = true;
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
  // Near the optimum (a warm start) the probing oracle's one extra back-solve per iteration costs less than the
  // quality function's search, though it takes a few more iterations: 8.5% fewer instructions in rpc-bench
  // --closed-loop (callgrind; cold solves, where it takes many more iterations, keep the quality function).
  opt->SetStringValue("mu_oracle", warm || primal_warm ? "probing" : "quality-function");
  // A primal warm start without multipliers (the contact schedule changed, so the rows did) starts from zero
  // constraint multipliers instead of IPOPT's least-squares estimate, which costs one more factorization: 3.5%
  // fewer instructions in rpc-bench --closed-loop, iterations +0.03 to +0.08 per solve.
  opt->SetNumericValue("constr_mult_init_max", !warm && primal_warm ? 0.0 : 1000.0);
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
  Ipopt::ApplicationReturnStatus st;
  {
    const Ma27Scope ours(s.our_ldl);  // IPOPT calls the KKT solver in this thread, inside these calls
    st = reopt ? s.app->ReOptimizeTNLP(Ipopt::GetRawPtr(s.tnlp)) : s.app->OptimizeTNLP(Ipopt::GetRawPtr(s.tnlp));
  }
  s.has_run = true;
  s.journal->enabled = false;
  // A stop at the time limit is reported as IPOPT's Maximum_CpuTime_Exceeded.
  result->ipopt_status = s.tnlp->deadline_hit && st == Ipopt::User_Requested_Stop
                             ? static_cast<int>(Ipopt::Maximum_CpuTime_Exceeded)
                             : static_cast<int>(st);
  result->status = solve_status_from_ipopt(result->ipopt_status);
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
