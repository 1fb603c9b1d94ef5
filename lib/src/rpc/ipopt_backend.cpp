#include "rpc/ipopt_backend.h"

#include <stdexcept>

#if __has_include("rpc/rpc_solver.h")
#include "rpc/rpc_solver.h"
#define CHEETAH_HAVE_RPC_SOLVER 1
#endif

namespace cheetah::rpc {

#ifdef CHEETAH_HAVE_RPC_SOLVER
namespace {
class IpoptBackend : public RpcSolverBackend {
 public:
  IpoptBackend(int num_legs, int max_segments, const RpcSolverOptions& o) : solver_(num_legs, max_segments, o) {}
  bool solve(const RpcProblem& p, const RpcSolution* warm, RpcSolution* out) override {
    return solver_.solve(p, warm, out);
  }
  const std::string& last_error() const override { return solver_.last_error(); }

 private:
  RpcNlpSolver solver_;
};
}  // namespace

std::unique_ptr<RpcSolverBackend> make_ipopt_backend(int num_legs, const RpcConfig& config, int print_level) {
  RpcSolverOptions o;
  o.max_iterations = config.max_iterations;
  o.max_cpu_time_s = config.max_cpu_time_s;
  o.tol = config.tol;
  o.linear_solver = config.linear_solver;
  o.print_level = print_level;
  o.warm_start = true;
  return std::make_unique<IpoptBackend>(num_legs, config.num_segments, o);
}
#else
std::unique_ptr<RpcSolverBackend> make_ipopt_backend(int, const RpcConfig&, int) {
  throw std::runtime_error("this build of the library has no RPC NLP solver (rpc/rpc_solver.h)");
}
#endif

}  // namespace cheetah::rpc
