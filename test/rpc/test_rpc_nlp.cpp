// The RPC NLP: exact derivatives against central finite differences, IPOPT's own derivative checker,
// linear growth of the non-zeros, every rpc-bench instance solving, JSON round trips and input refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../apps/rpc-bench/bench_instances.h"
#include "gait/gait_table.h"
#include "rpc/rpc_instance_json.h"
#include "rpc/rpc_nlp.h"
#include "rpc/rpc_solver.h"

namespace cheetah::rpc {
namespace {

using Dense = Eigen::MatrixXd;

Dense dense_jacobian(const RpcNlp& nlp, const std::vector<double>& x) {
  std::vector<int> ir(nlp.nnz_jacobian()), jc(nlp.nnz_jacobian());
  std::vector<double> v(nlp.nnz_jacobian());
  nlp.jacobian_structure(ir.data(), jc.data());
  nlp.jacobian_values(x.data(), v.data());
  Dense J = Dense::Zero(nlp.m(), nlp.n());
  for (int e = 0; e < nlp.nnz_jacobian(); ++e) J(ir[e], jc[e]) += v[e];
  return J;
}

Dense dense_hessian_lower(const RpcNlp& nlp, const std::vector<double>& x, double sigma,
                          const std::vector<double>& lambda) {
  std::vector<int> ir(nlp.nnz_hessian()), jc(nlp.nnz_hessian());
  std::vector<double> v(nlp.nnz_hessian());
  nlp.hessian_structure(ir.data(), jc.data());
  nlp.hessian_values(x.data(), sigma, lambda.data(), v.data());
  Dense H = Dense::Zero(nlp.n(), nlp.n());
  for (int e = 0; e < nlp.nnz_hessian(); ++e) {
    EXPECT_GE(ir[e], jc[e]) << "Hessian entry above the diagonal";
    H(ir[e], jc[e]) += v[e];
  }
  return H;
}

// grad of sigma J + lambda^T g, from the analytic gradient and Jacobian.
Eigen::VectorXd lagrangian_gradient(const RpcNlp& nlp, const std::vector<double>& x, double sigma,
                                    const std::vector<double>& lambda) {
  std::vector<double> g(nlp.n());
  nlp.gradient(x.data(), g.data());
  Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(g.data(), nlp.n());
  out += dense_jacobian(nlp, x).transpose() * Eigen::Map<const Eigen::VectorXd>(lambda.data(), nlp.m());
  return out;
}

double rel_err(double a, double b) { return std::fabs(a - b) / std::max(1.0, std::max(std::fabs(a), std::fabs(b))); }

// A random point near the references (forces in their stance ranges, yaw anywhere).
std::vector<double> random_point(const RpcNlp& nlp, std::mt19937* rng) {
  std::vector<double> x(nlp.n());
  nlp.reference_point(x.data());
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int v = 0; v < nlp.n(); ++v) x[v] += 0.1 * nd(*rng);
  for (int k = 0; k <= nlp.num_segments(); ++k) x[nlp.ix(k, 5)] += 2.0 * nd(*rng);
  for (int k = 0; k < nlp.num_segments(); ++k)
    for (int i = 0; i < nlp.num_legs(); ++i)
      for (int j = 0; j < 3; ++j) x[nlp.iff(k, i, j)] += 20.0 * nd(*rng);
  return x;
}

void check_derivatives(const RpcNlp& nlp, std::mt19937* rng, const std::string& what) {
  const std::vector<double> x = random_point(nlp, rng);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<double> lambda(nlp.m());
  for (double& l : lambda) l = nd(*rng);
  const double sigma = 0.7;
  const double h = 1e-5;
  const int n = nlp.n(), m = nlp.m();

  // Gradient and Jacobian.
  std::vector<double> grad(n);
  nlp.gradient(x.data(), grad.data());
  const Dense J = dense_jacobian(nlp, x);
  std::vector<double> xp = x, gp(m), gm(m);
  double worst_g = 0, worst_j = 0;
  for (int v = 0; v < n; ++v) {
    xp[v] = x[v] + h;
    const double fp = nlp.objective(xp.data());
    nlp.constraints(xp.data(), gp.data());
    xp[v] = x[v] - h;
    const double fm = nlp.objective(xp.data());
    nlp.constraints(xp.data(), gm.data());
    xp[v] = x[v];
    worst_g = std::max(worst_g, rel_err(grad[v], (fp - fm) / (2 * h)));
    for (int r = 0; r < m; ++r) worst_j = std::max(worst_j, rel_err(J(r, v), (gp[r] - gm[r]) / (2 * h)));
  }
  EXPECT_LT(worst_g, 1e-6) << what << ": objective gradient";
  EXPECT_LT(worst_j, 1e-6) << what << ": constraint Jacobian";

  // Lagrangian Hessian (lower triangle) against differences of the analytic Lagrangian gradient.
  const Dense H = dense_hessian_lower(nlp, x, sigma, lambda);
  double worst_h = 0;
  for (int v = 0; v < n; ++v) {
    xp[v] = x[v] + h;
    const Eigen::VectorXd lp = lagrangian_gradient(nlp, xp, sigma, lambda);
    xp[v] = x[v] - h;
    const Eigen::VectorXd lm = lagrangian_gradient(nlp, xp, sigma, lambda);
    xp[v] = x[v];
    const Eigen::VectorXd col = (lp - lm) / (2 * h);
    for (int r = v; r < n; ++r) {
      const double e = rel_err(H(r, v), col[r]);
      if (e > worst_h && e > 1e-6)
        std::printf("%s: H(%d,%d) = %g, differences %g (block %d)\n", what.c_str(), r, v, H(r, v), col[r], nlp.block());
      worst_h = std::max(worst_h, e);
    }
  }
  EXPECT_LT(worst_h, 1e-6) << what << ": Lagrangian Hessian";
}

RpcInstance instance_for_gait(const std::string& gait, double vx, double yaw_rate, int num_segments = 6) {
  bench::BenchScenario sc;
  sc.name = gait;
  sc.gait = gait;
  sc.vx_B = vx;
  sc.yaw_rate = yaw_rate;
  sc.num_segments = num_segments;
  return bench::make_bench_instance(sc);
}

TEST(RpcNlpDerivatives, EveryGaitMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  for (const GaitDef& g : standard_gaits()) {
    RpcInstance inst = instance_for_gait(g.name(), 0.8, 0.5);
    RpcNlp nlp(4, 16);
    std::string err;
    ASSERT_TRUE(nlp.configure(inst.problem, &err)) << err;
    check_derivatives(nlp, &rng, g.name());
  }
}

// The torque of a segment against a fine integration of the true one: the stance feet stay, the CoM moves on at
// its velocity (forces balance gravity, so it does not accelerate).  The NLP's angular-rate row must be zero
// at the integrated rate; with the lever arm taken at the knot it is off by dt I^-1 (dt/2 v x F).
TEST(RpcNlpDynamics, TorqueTakesTheLeverArmAtMidSegment) {
  RpcInstance inst = instance_for_gait("trot", 1.0, 0.0);
  RpcProblem& p = inst.problem;
  p.x0.segment<3>(3).setZero();
  p.x0.segment<3>(6) = Eigen::Vector3d(1.0, 0.4, 0.0);
  p.x0.segment<3>(9).setZero();
  RpcNlp nlp(4, 16);
  std::string err;
  ASSERT_TRUE(nlp.configure(p, &err)) << err;
  std::vector<double> x(nlp.n());
  nlp.reference_point(x.data());
  for (int j = 0; j < 12; ++j) x[nlp.ix(0, j)] = p.x0[j];
  int stance = 0;
  for (int i = 0; i < 4; ++i) stance += p.contact[0][i] ? 1 : 0;
  ASSERT_GT(stance, 0);
  const double dt = p.dt[0];
  const Eigen::Vector3d v = p.x0.segment<3>(6), c = p.x0.segment<3>(0);
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), tau_knot = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d I_inv = p.physics.inertia_B.inverse();
  const int steps = 20000;
  for (int i = 0; i < 4; ++i) {
    if (!p.contact[0][i]) continue;
    const Eigen::Vector3d r = p.p_foot0_W[i] - c;
    const Eigen::Vector3d f(3.0 * (i - 1.5), -2.0 * (i - 1.5), p.physics.mass * p.physics.gravity / stance);
    for (int j = 0; j < 3; ++j) {
      x[nlp.ir(0, i, j)] = r[j];
      x[nlp.iff(0, i, j)] = f[j];
    }
    F += f;
    tau_knot += r.cross(f);
    for (int s = 0; s < steps; ++s) {
      const double t = (s + 0.5) * dt / steps;
      dw += I_inv * ((r - v * t).cross(f)) * (dt / steps);
    }
  }
  for (int j = 0; j < 3; ++j) x[nlp.ix(1, 9 + j)] = dw[j];
  std::vector<double> g(nlp.m());
  nlp.constraints(x.data(), g.data());
  // Rows 9..11 of segment 0's dynamics block (the first rows of g) are the angular-rate update.
  const Eigen::Vector3d knot_error = dt * I_inv * tau_knot - dw;
  EXPECT_GT(knot_error.norm(), 1e-2) << "the test must tell the two lever arms apart";
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(g[9 + j], 0.0, 1e-9 + 1e-6 * dw.norm()) << j;
}

TEST(RpcNlpDerivatives, RandomContactSchedulesMatchFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    RpcInstance inst = instance_for_gait("trot", 0.5, 0.0);
    RpcProblem& p = inst.problem;
    for (int k = 0; k < p.num_segments(); ++k) {
      p.dt[k] = 0.02 + 0.08 * u(rng);
      for (int i = 0; i < 4; ++i) p.contact[k][i] = u(rng) < 0.5;
    }
    for (int i = 0; i < 4; ++i) p.foot_planted[i] = p.contact[0][i] && u(rng) < 0.7;
    // Non-trivial inertia (off-diagonal terms) and hip layout.
    p.physics.inertia_B << 0.07, 0.01, -0.005, 0.01, 0.26, 0.002, -0.005, 0.002, 0.242;
    RpcNlp nlp(4, 16);
    std::string err;
    ASSERT_TRUE(nlp.configure(p, &err)) << err;
    check_derivatives(nlp, &rng, "random schedule " + std::to_string(trial));
  }
}

TEST(RpcNlpSparsity, NonZerosGrowLinearly) {
  // A schedule that repeats every 4 segments (trot pairs, then all feet), so counts are exact affine in N.
  int nnz_j[3], nnz_h[3], n_var[3];
  const int Ns[3] = {4, 8, 16};
  for (int t = 0; t < 3; ++t) {
    bench::BenchScenario sc{"lin", "trot", 0.5, 0.0, 0.0, 0.0, 0.0, 0.05, Ns[t]};
    RpcInstance inst = bench::make_bench_instance(sc);
    for (int k = 0; k < Ns[t]; ++k)
      for (int i = 0; i < 4; ++i) {
        const int pat = k % 4;
        inst.problem.contact[k][i] = pat == 3 ? 1 : (((i == 0 || i == 3) ? 0 : 1) == pat / 2);
      }
    for (int i = 0; i < 4; ++i) inst.problem.foot_planted[i] = inst.problem.contact[0][i];
    RpcNlp nlp(4, 16);
    std::string err;
    ASSERT_TRUE(nlp.configure(inst.problem, &err)) << err;
    nnz_j[t] = nlp.nnz_jacobian();
    nnz_h[t] = nlp.nnz_hessian();
    n_var[t] = nlp.n();
  }
  EXPECT_EQ(nnz_j[2] - nnz_j[1], 2 * (nnz_j[1] - nnz_j[0])) << nnz_j[0] << " " << nnz_j[1] << " " << nnz_j[2];
  EXPECT_EQ(nnz_h[2] - nnz_h[1], 2 * (nnz_h[1] - nnz_h[0])) << nnz_h[0] << " " << nnz_h[1] << " " << nnz_h[2];
  // And sparse: far below the dense counts.
  EXPECT_LT(nnz_h[2], n_var[2] * 8);
  std::printf("nnz Jacobian N=4,8,16: %d %d %d; Hessian: %d %d %d\n", nnz_j[0], nnz_j[1], nnz_j[2], nnz_h[0],
              nnz_h[1], nnz_h[2]);
}

TEST(RpcNlpSolver, IpoptDerivativeCheckerFindsNoError) {
  RpcSolverOptions opt;
  opt.derivative_check = true;
  opt.max_iterations = 1;
  opt.max_cpu_time_s = 10.0;
  RpcNlpSolver solver(4, 16, opt);
  std::mt19937 rng(3);
  for (const char* gait : {"trot", "pronk"}) {
    // Short horizons: IPOPT's second-order checker costs O(n^2).
    RpcInstance inst = instance_for_gait(gait, 1.0, 1.0, 3);
    RpcNlp nlp(4, 16);
    std::string err;
    ASSERT_TRUE(nlp.configure(inst.problem, &err)) << err;
    std::vector<double> x = random_point(nlp, &rng);
    RpcSolution start, out;
    nlp.unpack(x.data(), &start);
    ASSERT_TRUE(solver.solve(inst.problem, &start, &out)) << solver.last_error();
    EXPECT_TRUE(solver.derivative_check_passed()) << gait;
  }
}

TEST(RpcNlpSolver, EveryBenchInstanceSolves) {
  RpcSolverOptions opt;
  opt.max_cpu_time_s = 5.0;  // no time limit in a test: the machine is shared
  opt.max_iterations = 200;
  RpcNlpSolver solver(4, 16, opt);
  for (const auto& sc : bench::bench_scenarios()) {
    RpcInstance inst = bench::make_bench_instance(sc);
    RpcSolution out;
    ASSERT_TRUE(solver.solve(inst.problem, nullptr, &out)) << solver.last_error();
    EXPECT_EQ(out.status, SolveStatus::kSuccess) << sc.name << " iterations " << out.iterations;
    // The solution satisfies the physics it claims: stance forces in the pyramid, swing forces zero, feet of
    // stance legs on the ground.
    const RpcProblem& p = inst.problem;
    for (int k = 0; k < p.num_segments(); ++k)
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d& f = out.f_W[k][i];
        if (p.contact[k][i]) {
          EXPECT_GE(f.z(), p.physics.f_z_min - 1e-6);
          EXPECT_LE(std::fabs(f.x()), p.physics.mu * f.z() + 1e-5);
          EXPECT_LE(std::fabs(f.y()), p.physics.mu * f.z() + 1e-5);
          EXPECT_NEAR(out.x[k][2] + out.r_W[k][i].z(), p.physics.ground_z, 1e-5) << sc.name;
        } else {
          EXPECT_EQ(f.norm(), 0.0);
        }
      }
    EXPECT_TRUE((out.x[0] - p.x0).norm() == 0.0);
    // Dynamics hold between knots (translational part, explicit check of 3.4-3.5).
    for (int k = 0; k < p.num_segments(); ++k) {
      Eigen::Vector3d F = Eigen::Vector3d::Zero();
      for (int i = 0; i < 4; ++i) F += out.f_W[k][i];
      const Eigen::Vector3d a = F / p.physics.mass + Eigen::Vector3d(0, 0, -p.physics.gravity);
      const Eigen::Vector3d v_next = out.x[k].segment<3>(6) + p.dt[k] * a;
      EXPECT_LT((v_next - out.x[k + 1].segment<3>(6)).norm(), 1e-5) << sc.name << " k=" << k;
    }
  }
}

TEST(RpcNlpSolver, WarmStartFromPreviousSolutionTakesFewerIterations) {
  RpcSolverOptions opt;
  opt.max_cpu_time_s = 5.0;
  RpcNlpSolver solver(4, 16, opt);
  RpcInstance inst = bench::make_bench_instance(bench::bench_scenarios()[2]);
  RpcSolution cold, warm;
  ASSERT_TRUE(solver.solve(inst.problem, nullptr, &cold));
  ASSERT_EQ(cold.status, SolveStatus::kSuccess);
  ASSERT_TRUE(solver.solve(inst.problem, &cold, &warm));
  ASSERT_EQ(warm.status, SolveStatus::kSuccess);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-5 * std::max(1.0, cold.cost));
}

TEST(RpcNlpSolver, RefusesBadInputWithAMessage) {
  RpcSolverOptions opt;
  opt.max_cpu_time_s = 5.0;  // the final solve must not depend on the load of a shared machine
  RpcNlpSolver solver(4, 16, opt);
  RpcInstance inst = bench::make_bench_instance(bench::bench_scenarios()[1]);
  RpcSolution out;
  RpcProblem p = inst.problem;
  p.x0[3] = std::nan("");
  EXPECT_FALSE(solver.solve(p, nullptr, &out));
  EXPECT_NE(solver.last_error().find("x0"), std::string::npos) << solver.last_error();
  p = inst.problem;
  p.dt[2] = -0.1;
  EXPECT_FALSE(solver.solve(p, nullptr, &out));
  EXPECT_NE(solver.last_error().find("dt[2]"), std::string::npos) << solver.last_error();
  p = inst.problem;
  p.dt.resize(20);
  EXPECT_FALSE(solver.solve(p, nullptr, &out));
  p = inst.problem;
  p.f_ref_W[1].pop_back();
  EXPECT_FALSE(solver.solve(p, nullptr, &out));
  EXPECT_NE(solver.last_error().find("f_ref_W"), std::string::npos) << solver.last_error();
  // Still usable after refusals.
  EXPECT_TRUE(solver.solve(inst.problem, nullptr, &out)) << solver.last_error();
  EXPECT_TRUE(out.ok());
}

TEST(RpcInstanceJson, RoundTripIsExact) {
  for (const auto& sc : bench::bench_scenarios()) {
    RpcInstance a = bench::make_bench_instance(sc);
    a.limits.r_max = 0.9;
    const std::string text = instance_to_json(a);
    RpcInstance b;
    std::string err;
    ASSERT_TRUE(instance_from_json(text, &b, &err)) << err;
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(instance_to_json(b), text);
    EXPECT_EQ(b.problem.contact, a.problem.contact);
    EXPECT_EQ(b.problem.x_ref[3], a.problem.x_ref[3]);
    EXPECT_EQ(b.problem.physics.inertia_B, a.problem.physics.inertia_B);
    EXPECT_EQ(b.limits.r_max, 0.9);
  }
  RpcSolverOptions opt;
  opt.max_cpu_time_s = 5.0;
  RpcNlpSolver solver(4, 16, opt);
  RpcInstance inst = bench::make_bench_instance(bench::bench_scenarios()[0]);
  RpcSolution s, t;
  ASSERT_TRUE(solver.solve(inst.problem, nullptr, &s));
  std::string err;
  ASSERT_TRUE(solution_from_json(solution_to_json(s), 4, &t, &err)) << err;
  EXPECT_EQ(t.cost, s.cost);
  EXPECT_EQ(t.x[5], s.x[5]);
  EXPECT_EQ(t.f_W[3][2], s.f_W[3][2]);
}

TEST(RpcInstanceJson, MalformedFilesNameTheKey) {
  RpcInstance a = bench::make_bench_instance(bench::bench_scenarios()[1]);
  const std::string text = instance_to_json(a);
  RpcInstance b;
  std::string err;
  EXPECT_FALSE(instance_from_json(text.substr(0, text.size() / 2), &b, &err));
  EXPECT_NE(err.find("JSON"), std::string::npos) << err;
  std::string bad = text;
  bad.replace(bad.find("\"mu\":"), 5, "\"mu_\":");
  EXPECT_FALSE(instance_from_json(bad, &b, &err));
  EXPECT_NE(err.find("physics.mu"), std::string::npos) << err;
  bad = text;
  const size_t pos = bad.find("\"x0\":[") + 6;
  bad.replace(pos, 1, "null");
  EXPECT_FALSE(instance_from_json(bad, &b, &err));
  EXPECT_NE(err.find("x0"), std::string::npos) << err;
  // Wrong JSON types name the key and what was expected.
  bad = text;
  bad.replace(bad.find("\"num_legs\":4"), 12, "\"num_legs\":\"4\"");
  EXPECT_FALSE(instance_from_json(bad, &b, &err));
  EXPECT_NE(err.find("key 'num_legs': must be a finite number"), std::string::npos) << err;
  bad = text;
  const size_t w = bad.find("\"weights\":{") + 10;
  bad.replace(w, bad.find('}', w) - w + 1, "[]");
  EXPECT_FALSE(instance_from_json(bad, &b, &err));
  EXPECT_NE(err.find("key 'weights': must be an object"), std::string::npos) << err;
  EXPECT_FALSE(instance_from_json("[1, 2]", &b, &err));
  EXPECT_NE(err.find("must be a JSON object"), std::string::npos) << err;
  EXPECT_FALSE(solution_from_json("{\"status\": 0", 4, nullptr, &err));
  EXPECT_NE(err.find("JSON: parse error at line 1"), std::string::npos) << err;
}

}  // namespace
}  // namespace cheetah::rpc
