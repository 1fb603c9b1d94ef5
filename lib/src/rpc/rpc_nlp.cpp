#include "rpc/rpc_nlp.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cheetah::rpc {
namespace {

constexpr double kInf = 1e20;  // IPOPT's default nlp_{lower,upper}_bound_inf is +-1e19

bool finite_vec(const Eigen::Ref<const Eigen::VectorXd>& v) { return v.allFinite(); }

// Writes (row, col, value) triplets in one fixed order: the same code gives the structure (values == nullptr)
// and the values (irow == nullptr), so the two can never disagree.
struct Emitter {
  int* irow;
  int* jcol;
  double* values;
  int count = 0;
  void add(int r, int c, double v) {
    if (irow) {
      irow[count] = r;
      jcol[count] = c;
    }
    if (values) values[count] = v;
    ++count;
  }
};

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

// R_z(psi) and its first and second derivatives.
void rz(double psi, Eigen::Matrix3d* R, Eigen::Matrix3d* dR, Eigen::Matrix3d* ddR) {
  const double c = std::cos(psi), s = std::sin(psi);
  if (R) *R << c, -s, 0, s, c, 0, 0, 0, 1;
  if (dR) *dR << -s, -c, 0, c, -s, 0, 0, 0, 0;
  if (ddR) *ddR << -c, s, 0, -s, -c, 0, 0, 0, 0;
}

}  // namespace

RpcNlp::RpcNlp(int num_legs, int max_segments) : num_legs_(num_legs), max_segments_(max_segments) {
  leg_rows_.reserve(static_cast<size_t>(std::max(0, max_segments * num_legs)));
  dyn_row_.reserve(static_cast<size_t>(std::max(0, max_segments)));
  lever_shift_.reserve(static_cast<size_t>(std::max(0, max_segments)));
  any_stance_.reserve(static_cast<size_t>(std::max(0, max_segments)));
  // Bounds scratch for pack() and reference_point(): the largest n and m a schedule can have.
  const size_t n_max = static_cast<size_t>(std::max(0, max_segments * (12 + 6 * num_legs) + 12));
  const size_t m_max = static_cast<size_t>(std::max(0, max_segments * (12 + 8 * num_legs)));
  scratch_xl_.reserve(n_max);
  scratch_xu_.reserve(n_max);
  scratch_gl_.reserve(m_max);
  scratch_gu_.reserve(m_max);
}

bool RpcNlp::configure(const RpcProblem& p, std::string* error) {
  auto fail = [&](const std::string& msg) {
    if (error) *error = msg;
    problem_ = nullptr;
    return false;
  };
  const int N = p.num_segments();
  const int L = num_legs_;
  if (p.num_legs != L) return fail("num_legs " + std::to_string(p.num_legs) + " != solver's " + std::to_string(L));
  if (N < 1 || N > max_segments_)
    return fail("number of segments " + std::to_string(N) + " outside [1, " + std::to_string(max_segments_) + "]");
  for (int k = 0; k < N; ++k)
    if (!(std::isfinite(p.dt[k]) && p.dt[k] > 0.0 && p.dt[k] < 10.0))
      return fail("dt[" + std::to_string(k) + "] must be finite and in (0, 10) s");
  if (static_cast<int>(p.contact.size()) != N) return fail("contact must have one row per segment");
  for (int k = 0; k < N; ++k)
    if (static_cast<int>(p.contact[k].size()) != L) return fail("contact[" + std::to_string(k) + "] must have num_legs entries");
  if (static_cast<int>(p.foot_planted.size()) != L) return fail("foot_planted must have num_legs entries");
  if (static_cast<int>(p.p_foot0_W.size()) != L) return fail("p_foot0_W must have num_legs entries");
  if (!finite_vec(p.x0)) return fail("x0 is not finite");
  for (int i = 0; i < L; ++i)
    if (!finite_vec(p.p_foot0_W[i])) return fail("p_foot0_W[" + std::to_string(i) + "] is not finite");
  if (static_cast<int>(p.x_ref.size()) != N) return fail("x_ref must have one state per segment (knots 1..N)");
  for (int k = 0; k < N; ++k)
    if (!finite_vec(p.x_ref[k])) return fail("x_ref[" + std::to_string(k) + "] is not finite");
  if (static_cast<int>(p.p_foot_ref_W.size()) != N || static_cast<int>(p.f_ref_W.size()) != N)
    return fail("p_foot_ref_W and f_ref_W must have one row per segment");
  for (int k = 0; k < N; ++k) {
    if (static_cast<int>(p.p_foot_ref_W[k].size()) != L || static_cast<int>(p.f_ref_W[k].size()) != L)
      return fail("p_foot_ref_W[" + std::to_string(k) + "] / f_ref_W[" + std::to_string(k) + "] must have num_legs entries");
    for (int i = 0; i < L; ++i)
      if (!finite_vec(p.p_foot_ref_W[k][i]) || !finite_vec(p.f_ref_W[k][i]))
        return fail("p_foot_ref_W / f_ref_W [" + std::to_string(k) + "][" + std::to_string(i) + "] is not finite");
  }
  const auto& w = p.weights;
  if (!finite_vec(w.Q) || !finite_vec(w.R_foot) || !finite_vec(w.R_force) || (w.Q.array() < 0).any() ||
      (w.R_foot.array() < 0).any() || (w.R_force.array() < 0).any())
    return fail("weights must be finite and non-negative");
  const auto& ph = p.physics;
  if (!(std::isfinite(ph.mass) && ph.mass > 0)) return fail("physics.mass must be positive");
  if (!ph.inertia_B.allFinite() || ph.inertia_B.determinant() <= 0)
    return fail("physics.inertia_B must be finite and positive definite");
  if (static_cast<int>(ph.hip_B.size()) != L) return fail("physics.hip_B must have num_legs entries");
  for (int i = 0; i < L; ++i)
    if (!finite_vec(ph.hip_B[i])) return fail("physics.hip_B is not finite");
  if (!(std::isfinite(ph.gravity) && std::isfinite(ph.mu) && ph.mu > 0 && std::isfinite(ph.tan_beta) &&
        ph.tan_beta > 0 && std::isfinite(ph.ground_z)))
    return fail("physics: gravity, mu > 0, tan_beta > 0 and ground_z must be finite");
  if (!(std::isfinite(ph.f_z_min) && std::isfinite(ph.f_z_max) && ph.f_z_min >= 0 && ph.f_z_max > ph.f_z_min))
    return fail("physics: need 0 <= f_z_min < f_z_max");
  if (!(std::isfinite(ph.p_z_min) && std::isfinite(ph.p_z_max) && ph.p_z_max > ph.p_z_min))
    return fail("physics: need p_z_min < p_z_max");

  problem_ = &p;
  inertia_inv_B_ = ph.inertia_B.inverse();
  N_ = N;
  n_ = N * block() + 12;
  leg_rows_.assign(static_cast<size_t>(N * L), LegRows{});
  dyn_row_.assign(static_cast<size_t>(N), 0);
  // The torque's lever arms at the middle of each segment: the foot stays while the CoM moves on, so the mean
  // lever arm is r_k - (dt/2) pdot.  The CoM velocity is taken from x_0 (k = 0) and the reference (k >= 1),
  // horizontal part only, so that the problem stays as nonlinear as with r_k alone (docs/rpc.md).
  lever_shift_.assign(static_cast<size_t>(N), Eigen::Vector3d::Zero());
  for (int k = 0; k < N; ++k) {
    const StateVec& xv = k == 0 ? p.x0 : p.x_ref[k - 1];
    lever_shift_[k] = Eigen::Vector3d(0.5 * p.dt[k] * xv[6], 0.5 * p.dt[k] * xv[7], 0.0);
  }
  any_stance_.assign(static_cast<size_t>(N), 0);
  int row = 0;
  for (int k = 0; k < N; ++k) {
    dyn_row_[k] = row;
    row += 12;
    for (int i = 0; i < L; ++i) {
      LegRows& lr = leg_rows_[k * L + i];
      if (!stance(k, i)) continue;
      any_stance_[k] = 1;
      if (!fixed_foot(k, i)) {
        lr.ground = row++;
        lr.kin = row++;
      }
      lr.friction = row;
      row += 4;
      if (k + 1 < N && stance(k + 1, i)) {
        lr.noslip = row;
        row += 2;
      }
    }
  }
  m_ = row;
  scratch_xl_.resize(static_cast<size_t>(n_));
  scratch_xu_.resize(static_cast<size_t>(n_));
  scratch_gl_.resize(static_cast<size_t>(m_));
  scratch_gu_.resize(static_cast<size_t>(m_));
  nnz_jac_ = jacobian_impl(nullptr, nullptr, nullptr, nullptr);
  nnz_hess_ = hessian_impl(nullptr, 0.0, nullptr, nullptr, nullptr, nullptr);
  if (error) error->clear();
  return true;
}

void RpcNlp::bounds(double* xl, double* xu, double* gl, double* gu) const {
  const RpcProblem& p = *problem_;
  const auto& ph = p.physics;
  const int L = num_legs_;
  for (int v = 0; v < n_; ++v) {
    xl[v] = -kInf;
    xu[v] = kInf;
  }
  for (int k = 0; k <= N_; ++k) {
    if (k == 0) {
      for (int j = 0; j < 12; ++j) xl[ix(0, j)] = xu[ix(0, j)] = p.x0[j];
    } else {
      xl[ix(k, 2)] = ph.p_z_min;
      xu[ix(k, 2)] = ph.p_z_max;
      for (int j = 3; j < 5; ++j) {
        xl[ix(k, j)] = -limits_.roll_pitch_max;
        xu[ix(k, j)] = limits_.roll_pitch_max;
      }
      for (int j = 6; j < 9; ++j) {
        xl[ix(k, j)] = -limits_.vel_max;
        xu[ix(k, j)] = limits_.vel_max;
      }
      for (int j = 9; j < 12; ++j) {
        xl[ix(k, j)] = -limits_.omega_max;
        xu[ix(k, j)] = limits_.omega_max;
      }
    }
    if (k == N_) break;
    for (int i = 0; i < L; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (fixed_foot(k, i)) {
          xl[ir(k, i, j)] = xu[ir(k, i, j)] = p.p_foot0_W[i][j] - p.x0[j];
        } else if (swing_r(k, i)) {
          xl[ir(k, i, j)] = xu[ir(k, i, j)] = 0.0;
        } else {
          xl[ir(k, i, j)] = -limits_.r_max;
          xu[ir(k, i, j)] = limits_.r_max;
        }
      }
      if (stance(k, i)) {
        const double fxy = ph.mu * ph.f_z_max;
        xl[iff(k, i, 0)] = xl[iff(k, i, 1)] = -fxy;
        xu[iff(k, i, 0)] = xu[iff(k, i, 1)] = fxy;
        xl[iff(k, i, 2)] = ph.f_z_min;
        xu[iff(k, i, 2)] = ph.f_z_max;
      } else {
        for (int j = 0; j < 3; ++j) xl[iff(k, i, j)] = xu[iff(k, i, j)] = 0.0;
      }
    }
  }
  for (int k = 0; k < N_; ++k) {
    for (int j = 0; j < 12; ++j) gl[dyn_row_[k] + j] = gu[dyn_row_[k] + j] = 0.0;
    for (int i = 0; i < L; ++i) {
      const LegRows& lr = rows(k, i);
      if (lr.ground >= 0) gl[lr.ground] = gu[lr.ground] = ph.ground_z;
      if (lr.kin >= 0) {
        gl[lr.kin] = -kInf;
        gu[lr.kin] = 0.0;
      }
      if (lr.friction >= 0) {
        for (int a = 0; a < 2; ++a) {
          gl[lr.friction + 2 * a] = -kInf;  // f_a - mu f_z <= 0
          gu[lr.friction + 2 * a] = 0.0;
          gl[lr.friction + 2 * a + 1] = 0.0;  // f_a + mu f_z >= 0
          gu[lr.friction + 2 * a + 1] = kInf;
        }
      }
      if (lr.noslip >= 0) gl[lr.noslip] = gu[lr.noslip] = gl[lr.noslip + 1] = gu[lr.noslip + 1] = 0.0;
    }
  }
}

void RpcNlp::reference_point(double* x) const {
  const RpcProblem& p = *problem_;
  for (int j = 0; j < 12; ++j) x[ix(0, j)] = p.x0[j];
  for (int k = 1; k <= N_; ++k)
    for (int j = 0; j < 12; ++j) x[ix(k, j)] = p.x_ref[k - 1][j];
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < num_legs_; ++i)
      for (int j = 0; j < 3; ++j) {
        x[ir(k, i, j)] = p.p_foot_ref_W[k][i][j] - x[ix(k, j)];
        x[iff(k, i, j)] = stance(k, i) ? p.f_ref_W[k][i][j] : 0.0;
      }
  bounds(scratch_xl_.data(), scratch_xu_.data(), scratch_gl_.data(), scratch_gu_.data());
  for (int v = 0; v < n_; ++v) x[v] = std::min(std::max(x[v], scratch_xl_[v]), scratch_xu_[v]);
}

bool RpcNlp::pack(const RpcSolution& s, double* x) const {
  if (static_cast<int>(s.x.size()) != N_ + 1 || static_cast<int>(s.r_W.size()) != N_ ||
      static_cast<int>(s.f_W.size()) != N_)
    return false;
  for (int k = 0; k < N_; ++k)
    if (static_cast<int>(s.r_W[k].size()) != num_legs_ || static_cast<int>(s.f_W[k].size()) != num_legs_) return false;
  for (int k = 0; k <= N_; ++k)
    for (int j = 0; j < 12; ++j) x[ix(k, j)] = s.x[k][j];
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < num_legs_; ++i)
      for (int j = 0; j < 3; ++j) {
        x[ir(k, i, j)] = s.r_W[k][i][j];
        x[iff(k, i, j)] = s.f_W[k][i][j];
      }
  for (int v = 0; v < n_; ++v)
    if (!std::isfinite(x[v])) return false;
  bounds(scratch_xl_.data(), scratch_xu_.data(), scratch_gl_.data(), scratch_gu_.data());
  for (int v = 0; v < n_; ++v)
    if (scratch_xl_[v] == scratch_xu_[v]) x[v] = scratch_xl_[v];
  return true;
}

void RpcNlp::unpack(const double* x, RpcSolution* out) const {
  out->x.resize(N_ + 1);
  out->r_W.resize(N_);
  out->f_W.resize(N_);
  for (int k = 0; k <= N_; ++k)
    for (int j = 0; j < 12; ++j) out->x[k][j] = x[ix(k, j)];
  for (int k = 0; k < N_; ++k) {
    out->r_W[k].resize(num_legs_);
    out->f_W[k].resize(num_legs_);
    for (int i = 0; i < num_legs_; ++i)
      for (int j = 0; j < 3; ++j) {
        out->r_W[k][i][j] = swing_r(k, i) ? problem_->p_foot_ref_W[k][i][j] - x[ix(k, j)] : x[ir(k, i, j)];
        out->f_W[k][i][j] = x[iff(k, i, j)];
      }
  }
}

double RpcNlp::objective(const double* x) const {
  const RpcProblem& p = *problem_;
  const auto& w = p.weights;
  double J = 0.0;
  for (int k = 1; k <= N_; ++k)
    for (int j = 0; j < 12; ++j) {
      const double e = x[ix(k, j)] - p.x_ref[k - 1][j];
      J += w.Q[j] * e * e;
    }
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < num_legs_; ++i)
      for (int j = 0; j < 3; ++j) {
        const double ep = swing_r(k, i) ? 0.0 : x[ix(k, j)] + x[ir(k, i, j)] - p.p_foot_ref_W[k][i][j];
        const double ef = x[iff(k, i, j)] - p.f_ref_W[k][i][j];
        J += w.R_foot[j] * ep * ep + w.R_force[j] * ef * ef;
      }
  return J;
}

void RpcNlp::gradient(const double* x, double* g) const {
  const RpcProblem& p = *problem_;
  const auto& w = p.weights;
  std::fill(g, g + n_, 0.0);
  for (int k = 1; k <= N_; ++k)
    for (int j = 0; j < 12; ++j) g[ix(k, j)] += 2.0 * w.Q[j] * (x[ix(k, j)] - p.x_ref[k - 1][j]);
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < num_legs_; ++i)
      for (int j = 0; j < 3; ++j) {
        if (!swing_r(k, i)) {
          const double ep = 2.0 * w.R_foot[j] * (x[ix(k, j)] + x[ir(k, i, j)] - p.p_foot_ref_W[k][i][j]);
          g[ix(k, j)] += ep;
          g[ir(k, i, j)] += ep;
        }
        g[iff(k, i, j)] += 2.0 * w.R_force[j] * (x[iff(k, i, j)] - p.f_ref_W[k][i][j]);
      }
}

Eigen::Vector3d RpcNlp::segment_torque_W(const double* x, int k) const {
  Eigen::Vector3d tau_W = Eigen::Vector3d::Zero();
  for (int i = 0; i < num_legs_; ++i)
    if (stance(k, i))
      tau_W += (Eigen::Map<const Eigen::Vector3d>(x + ir(k, i, 0)) - lever_shift_[k])
                   .cross(Eigen::Map<const Eigen::Vector3d>(x + iff(k, i, 0)));
  return tau_W;
}

void RpcNlp::constraints(const double* x, double* g) const {
  const RpcProblem& p = *problem_;
  const auto& ph = p.physics;
  const double m = ph.mass;
  const Eigen::Vector3d g_W(0.0, 0.0, -ph.gravity);
  for (int k = 0; k < N_; ++k) {
    const double dt = p.dt[k];
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (int i = 0; i < num_legs_; ++i)
      if (stance(k, i)) F += Eigen::Map<const Eigen::Vector3d>(x + iff(k, i, 0));
    const Eigen::Vector3d tau_W = segment_torque_W(x, k);
    Eigen::Matrix3d R;
    rz(x[ix(k, 5)], &R, nullptr, nullptr);
    const Eigen::Vector3d acc = F / m + g_W;
    const Eigen::Vector3d alpha = inertia_inv_B_ * (R.transpose() * tau_W);
    double* gd = g + dyn_row_[k];
    for (int j = 0; j < 3; ++j) {
      gd[j] = x[ix(k + 1, j)] - x[ix(k, j)] - dt * x[ix(k, 6 + j)] - 0.5 * dt * dt * acc[j];
      gd[3 + j] = x[ix(k + 1, 3 + j)] - x[ix(k, 3 + j)] - dt * x[ix(k, 9 + j)] - 0.5 * dt * dt * alpha[j];
      gd[6 + j] = x[ix(k + 1, 6 + j)] - x[ix(k, 6 + j)] - dt * acc[j];
      gd[9 + j] = x[ix(k + 1, 9 + j)] - x[ix(k, 9 + j)] - dt * alpha[j];
    }
    const double psi = x[ix(k, 5)];
    const double c = std::cos(psi), s = std::sin(psi);
    const double tb2 = ph.tan_beta * ph.tan_beta;
    for (int i = 0; i < num_legs_; ++i) {
      const LegRows& lr = rows(k, i);
      if (lr.ground >= 0) g[lr.ground] = x[ix(k, 2)] + x[ir(k, i, 2)];
      if (lr.kin >= 0) {
        const Eigen::Vector3d& h = ph.hip_B[i];
        const double dx = x[ir(k, i, 0)] - (c * h.x() - s * h.y());
        const double dy = x[ir(k, i, 1)] - (s * h.x() + c * h.y());
        const double pz = x[ix(k, 2)];
        g[lr.kin] = dx * dx + dy * dy - tb2 * pz * pz;
      }
      if (lr.friction >= 0) {
        const double fz = x[iff(k, i, 2)];
        for (int a = 0; a < 2; ++a) {
          g[lr.friction + 2 * a] = x[iff(k, i, a)] - ph.mu * fz;
          g[lr.friction + 2 * a + 1] = x[iff(k, i, a)] + ph.mu * fz;
        }
      }
      if (lr.noslip >= 0)
        for (int a = 0; a < 2; ++a)
          g[lr.noslip + a] = x[ix(k + 1, a)] + x[ir(k + 1, i, a)] - x[ix(k, a)] - x[ir(k, i, a)];
    }
  }
}

int RpcNlp::jacobian_impl(const double* x, int* irow, int* jcol, double* values) const {
  const RpcProblem& p = *problem_;
  const auto& ph = p.physics;
  const double m = ph.mass;
  const double tb2 = ph.tan_beta * ph.tan_beta;
  Emitter e{irow, jcol, values};
  for (int k = 0; k < N_; ++k) {
    const double dt = p.dt[k];
    const int r0 = dyn_row_[k];
    // Angular input a = I^-1 R_z(psi)^T tau_W; its partials (only needed for values).
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    Eigen::Vector3d da_dpsi = Eigen::Vector3d::Zero();
    if (x && any_stance_[k]) {
      Eigen::Matrix3d R, dR;
      rz(x[ix(k, 5)], &R, &dR, nullptr);
      M = inertia_inv_B_ * R.transpose();
      da_dpsi = inertia_inv_B_ * (dR.transpose() * segment_torque_W(x, k));
    }
    // Translational rows p (r0 + j) and pdot (r0 + 6 + j).
    for (int j = 0; j < 3; ++j) {
      e.add(r0 + j, ix(k, j), -1.0);
      e.add(r0 + j, ix(k, 6 + j), -dt);
      for (int i = 0; i < num_legs_; ++i)
        if (stance(k, i)) e.add(r0 + j, iff(k, i, j), -0.5 * dt * dt / m);
      e.add(r0 + j, ix(k + 1, j), 1.0);
    }
    for (int j = 0; j < 3; ++j) {
      e.add(r0 + 6 + j, ix(k, 6 + j), -1.0);
      for (int i = 0; i < num_legs_; ++i)
        if (stance(k, i)) e.add(r0 + 6 + j, iff(k, i, j), -dt / m);
      e.add(r0 + 6 + j, ix(k + 1, 6 + j), 1.0);
    }
    // Angular rows Theta (r0 + 3 + j, coefficient dt^2/2) and Thetadot (r0 + 9 + j, coefficient dt).
    for (int grp = 0; grp < 2; ++grp) {
      const double coef = grp == 0 ? 0.5 * dt * dt : dt;
      const int rowb = r0 + (grp == 0 ? 3 : 9);
      const int colb = grp == 0 ? 3 : 9;
      for (int j = 0; j < 3; ++j) {
        const int row = rowb + j;
        // d/dpsi: -1 on the yaw row of the Theta group plus the torque mapping's yaw dependence.
        if (any_stance_[k] || (grp == 0 && j == 2)) {
          double v = 0.0;
          if (x) v = (grp == 0 && j == 2 ? -1.0 : 0.0) - coef * da_dpsi[j];
          e.add(row, ix(k, 5), v);
        }
        if (!(grp == 0 && j == 2)) e.add(row, ix(k, colb + j), -1.0);
        if (grp == 0) e.add(row, ix(k, 9 + j), -dt);
        for (int i = 0; i < num_legs_; ++i) {
          if (!stance(k, i)) continue;
          Eigen::Matrix3d Ar, Af;  // da/dr_i = -M [f]x, da/df_i = M [r]x
          if (x) {
            Ar = -M * cross_matrix(Eigen::Map<const Eigen::Vector3d>(x + iff(k, i, 0)));
            Af = M * cross_matrix(Eigen::Map<const Eigen::Vector3d>(x + ir(k, i, 0)) - lever_shift_[k]);
          }
          for (int a = 0; a < 3; ++a) e.add(row, ir(k, i, a), x ? -coef * Ar(j, a) : 0.0);
          for (int a = 0; a < 3; ++a) e.add(row, iff(k, i, a), x ? -coef * Af(j, a) : 0.0);
        }
        e.add(row, ix(k + 1, colb + j), 1.0);
      }
    }
    // Per-leg rows.
    double c = 1.0, s = 0.0;
    if (x) {
      c = std::cos(x[ix(k, 5)]);
      s = std::sin(x[ix(k, 5)]);
    }
    for (int i = 0; i < num_legs_; ++i) {
      const LegRows& lr = rows(k, i);
      if (lr.ground >= 0) {
        e.add(lr.ground, ix(k, 2), 1.0);
        e.add(lr.ground, ir(k, i, 2), 1.0);
      }
      if (lr.kin >= 0) {
        double dx = 0, dy = 0, ddx = 0, ddy = 0, pz = 0;
        if (x) {
          const Eigen::Vector3d& h = ph.hip_B[i];
          dx = x[ir(k, i, 0)] - (c * h.x() - s * h.y());
          dy = x[ir(k, i, 1)] - (s * h.x() + c * h.y());
          ddx = s * h.x() + c * h.y();
          ddy = -c * h.x() + s * h.y();
          pz = x[ix(k, 2)];
        }
        e.add(lr.kin, ix(k, 2), -2.0 * tb2 * pz);
        e.add(lr.kin, ix(k, 5), 2.0 * (dx * ddx + dy * ddy));
        e.add(lr.kin, ir(k, i, 0), 2.0 * dx);
        e.add(lr.kin, ir(k, i, 1), 2.0 * dy);
      }
      if (lr.friction >= 0) {
        for (int a = 0; a < 2; ++a) {
          e.add(lr.friction + 2 * a, iff(k, i, a), 1.0);
          e.add(lr.friction + 2 * a, iff(k, i, 2), -ph.mu);
          e.add(lr.friction + 2 * a + 1, iff(k, i, a), 1.0);
          e.add(lr.friction + 2 * a + 1, iff(k, i, 2), ph.mu);
        }
      }
      if (lr.noslip >= 0) {
        for (int a = 0; a < 2; ++a) {
          e.add(lr.noslip + a, ix(k, a), -1.0);
          e.add(lr.noslip + a, ir(k, i, a), -1.0);
          e.add(lr.noslip + a, ix(k + 1, a), 1.0);
          e.add(lr.noslip + a, ir(k + 1, i, a), 1.0);
        }
      }
    }
  }
  return e.count;
}

int RpcNlp::hessian_impl(const double* x, double sigma, const double* lambda, int* irow, int* jcol,
                          double* values) const {
  const RpcProblem& p = *problem_;
  const auto& ph = p.physics;
  const auto& w = p.weights;
  const double tb2 = ph.tan_beta * ph.tan_beta;
  Emitter e{irow, jcol, values};
  const bool val = values != nullptr;
  for (int k = 0; k <= N_; ++k) {
    // State diagonal: cost Q (k >= 1), foot cost on p (k < N), kinematic rows on p_z and yaw, torque on yaw.
    double diag[12] = {0};
    Eigen::Vector3d nu = Eigen::Vector3d::Zero(), dnu = Eigen::Vector3d::Zero(), ddnu = Eigen::Vector3d::Zero();
    double lam_kin[8] = {0};
    double ddx_dpsi[8] = {0}, ddy_dpsi[8] = {0};
    if (val) {
      if (k >= 1)
        for (int j = 0; j < 12; ++j) diag[j] += sigma * 2.0 * w.Q[j];
      if (k < N_) {
        int legs_with_foot_term = 0;
        for (int i = 0; i < num_legs_; ++i) legs_with_foot_term += swing_r(k, i) ? 0 : 1;
        for (int j = 0; j < 3; ++j) diag[j] += sigma * 2.0 * w.R_foot[j] * legs_with_foot_term;
        if (any_stance_[k]) {
          // Multipliers of the angular rows folded into one 3-vector w; the torque term is w^T I^-1 R_z^T tau.
          const double dt = p.dt[k];
          const int r0 = dyn_row_[k];
          Eigen::Vector3d wv;
          for (int j = 0; j < 3; ++j) wv[j] = -0.5 * dt * dt * lambda[r0 + 3 + j] - dt * lambda[r0 + 9 + j];
          Eigen::Matrix3d R, dR, ddR;
          rz(x[ix(k, 5)], &R, &dR, &ddR);
          const Eigen::Vector3d v = inertia_inv_B_.transpose() * wv;
          nu = R * v;
          dnu = dR * v;
          ddnu = ddR * v;
          diag[5] += ddnu.dot(segment_torque_W(x, k));
        }
        const double c = std::cos(x[ix(k, 5)]), s = std::sin(x[ix(k, 5)]);
        for (int i = 0; i < num_legs_; ++i) {
          const LegRows& lr = rows(k, i);
          if (lr.kin < 0) continue;
          const double lam = lambda[lr.kin];
          const Eigen::Vector3d& h = ph.hip_B[i];
          const double dx = x[ir(k, i, 0)] - (c * h.x() - s * h.y());
          const double dy = x[ir(k, i, 1)] - (s * h.x() + c * h.y());
          const double ddx = s * h.x() + c * h.y(), ddy = -c * h.x() + s * h.y();
          const double d2x = c * h.x() - s * h.y(), d2y = s * h.x() + c * h.y();
          lam_kin[i] = lam;
          ddx_dpsi[i] = ddx;
          ddy_dpsi[i] = ddy;
          diag[5] += 2.0 * lam * (ddx * ddx + ddy * ddy + dx * d2x + dy * d2y);
          diag[2] += -2.0 * lam * tb2;
        }
      }
    }
    for (int j = 0; j < 12; ++j) e.add(ix(k, j), ix(k, j), diag[j]);
    if (k == N_) break;
    for (int i = 0; i < num_legs_; ++i) {
      const bool st = stance(k, i);
      const bool kin = rows(k, i).kin >= 0;
      Eigen::Vector3d rv = Eigen::Vector3d::Zero(), fv = Eigen::Vector3d::Zero();
      if (val) {
        rv = Eigen::Map<const Eigen::Vector3d>(x + ir(k, i, 0));
        fv = Eigen::Map<const Eigen::Vector3d>(x + iff(k, i, 0));
      }
      if (!swing_r(k, i)) {
        for (int j = 0; j < 3; ++j) {
          double v = 0.0;
          if (val) v = sigma * 2.0 * w.R_foot[j] + (kin && j < 2 ? 2.0 * lam_kin[i] : 0.0);
          e.add(ir(k, i, j), ir(k, i, j), v);
        }
        for (int j = 0; j < 3; ++j) e.add(ir(k, i, j), ix(k, j), val ? sigma * 2.0 * w.R_foot[j] : 0.0);
      }
      // Force cost (also on fixed swing forces, so the matrix is exact everywhere).
      for (int b = 0; b < 3; ++b) e.add(iff(k, i, b), iff(k, i, b), val ? sigma * 2.0 * w.R_force[b] : 0.0);
      if (!st) continue;
      // (r, psi): torque term (f x nu')_a plus the kinematic row.
      const Eigen::Vector3d f_x_dnu = fv.cross(dnu);
      for (int a = 0; a < 3; ++a) {
        double v = 0.0;
        if (val) {
          v = f_x_dnu[a];
          if (kin && a == 0) v += 2.0 * lam_kin[i] * ddx_dpsi[i];
          if (kin && a == 1) v += 2.0 * lam_kin[i] * ddy_dpsi[i];
        }
        e.add(ir(k, i, a), ix(k, 5), v);
      }
      const Eigen::Vector3d dnu_x_r = dnu.cross(rv - lever_shift_[k]);
      for (int b = 0; b < 3; ++b) e.add(iff(k, i, b), ix(k, 5), val ? dnu_x_r[b] : 0.0);
      // (f_b, r_a), a != b: nu . (e_a x e_b)
      for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a) {
          if (a == b) continue;
          double v = 0.0;
          if (val) {
            const int c3 = 3 - a - b;
            const double sign = ((a + 1) % 3 == b) ? 1.0 : -1.0;  // e_a x e_b = +-e_c
            v = sign * nu[c3];
          }
          e.add(iff(k, i, b), ir(k, i, a), v);
        }
    }
  }
  return e.count;
}

}  // namespace cheetah::rpc
