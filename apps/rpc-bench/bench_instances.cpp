#include "bench_instances.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gait/gait_table.h"

namespace cheetah::rpc::bench {
namespace {

constexpr double kHeight = 0.29;  // Mini Cheetah nominal CoM height [m]

Eigen::Vector3d rot_z(double psi, const Eigen::Vector3d& v) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

struct RefTrajectory {
  StateVec x0;
  Eigen::Vector3d v_cmd_B;
  double yaw_rate;
  // Reference state at time t (may be negative): constant commanded twist from x0's position and yaw.
  StateVec at(double t) const {
    StateVec x = StateVec::Zero();
    const double psi0 = x0[5];
    const double psi = psi0 + yaw_rate * t;
    Eigen::Vector3d p;
    if (std::fabs(yaw_rate) > 1e-9) {
      // Integral of R_z(psi0 + w s) v ds over [0, t].
      const double w = yaw_rate;
      const Eigen::Vector3d v = v_cmd_B;
      const double a = (std::sin(psi) - std::sin(psi0)) / w, b = (std::cos(psi0) - std::cos(psi)) / w;
      p = Eigen::Vector3d(a * v.x() - b * v.y(), b * v.x() + a * v.y(), 0.0);
    } else {
      p = rot_z(psi0, v_cmd_B) * t;
    }
    x.segment<3>(0) = Eigen::Vector3d(x0[0], x0[1], kHeight) + Eigen::Vector3d(p.x(), p.y(), 0.0);
    x[5] = psi;
    x.segment<3>(6) = rot_z(psi, v_cmd_B);
    x[11] = yaw_rate;
    return x;
  }
};

}  // namespace

const std::vector<BenchScenario>& bench_scenarios() {
  static const std::vector<BenchScenario> list = {
      {"stand", "stand", 0.0, 0.0, 0.0, 0.0, 0.0, 0.05, 10},
      {"trot_in_place", "trot", 0.0, 0.0, 0.0, 0.0, 0.0, 0.05, 10},
      {"trot_1mps", "trot", 1.0, 0.0, 0.0, 0.0, 0.0, 0.05, 10},
      {"turn_2radps", "trot", 0.0, 0.0, 2.0, 0.0, 0.0, 0.05, 10},
      {"lateral_1mps", "trot", 0.0, 1.0, 0.0, 0.0, 0.0, 0.05, 10},
      {"bound", "bound", 1.0, 0.0, 0.0, 0.0, 0.0, 0.05, 10},
      {"pronk_flight", "pronk", 0.5, 0.0, 0.0, 0.0, 0.0, 0.05, 10},
      {"pushed_lateral_1p5", "trot", 0.0, 0.0, 0.0, 0.0, 1.5, 0.05, 10},
      {"running_trot", "running_trot", 2.0, 0.0, 0.0, 0.0, 0.0, 0.05, 10},
  };
  return list;
}

RpcInstance make_bench_instance(const BenchScenario& sc) {
  const GaitDef* gait = find_gait(sc.gait);
  if (!gait) throw std::invalid_argument("unknown gait '" + sc.gait + "'");
  RpcInstance inst;
  inst.name = sc.name;
  RpcProblem& p = inst.problem;
  const int L = 4;
  const int N = sc.num_segments;
  p.num_legs = L;
  RpcPhysics& ph = p.physics;
  ph.hip_B = {{0.19, -0.049, 0.0}, {0.19, 0.049, 0.0}, {-0.19, -0.049, 0.0}, {-0.19, 0.049, 0.0}};
  const double period = gait->is_static() ? 0.5 : gait->period_s;
  const double t_stance = gait->is_static() ? 0.5 : gait->switching_phase * period;
  const double horizon = period;
  p.dt.assign(N, horizon / N);

  // Scheduled contact at time t (thesis 2.25-2.26).
  auto phase = [&](int leg, double t) {
    if (gait->is_static()) return 0.5;
    double ph_i = std::fmod(sc.phase0 + t / period + gait->offset[leg], 1.0);
    if (ph_i < 0) ph_i += 1.0;
    return ph_i;
  };
  auto in_stance = [&](int leg, double t) { return gait->is_static() || phase(leg, t) <= gait->switching_phase; };

  RefTrajectory ref;
  ref.x0 = StateVec::Zero();
  ref.x0[2] = kHeight;
  ref.v_cmd_B = Eigen::Vector3d(sc.vx_B, sc.vy_B, 0.0);
  ref.yaw_rate = sc.yaw_rate;
  StateVec x0 = ref.at(0.0);
  x0[6] += sc.push_vx_W;
  x0[7] += sc.push_vy_W;
  p.x0 = x0;

  std::vector<double> t_mid(N), t_start(N + 1, 0.0);
  for (int k = 0; k < N; ++k) {
    t_start[k + 1] = t_start[k] + p.dt[k];
    t_mid[k] = 0.5 * (t_start[k] + t_start[k + 1]);
  }
  p.contact.assign(N, std::vector<uint8_t>(L, 0));
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < L; ++i) p.contact[k][i] = in_stance(i, t_mid[k]) ? 1 : 0;
  p.foot_planted.assign(L, 0);
  for (int i = 0; i < L; ++i) p.foot_planted[i] = p.contact[0][i];

  // Hip-centred footstep with the capture-point term (Appendix C): hip at touchdown + v t_stance / 2
  // + sqrt(z / g) (v_now - v_cmd).
  const Eigen::Vector3d v_err = x0.segment<3>(6) - ref.at(0.0).segment<3>(6);
  auto footstep = [&](int leg, double t_td) {
    const StateVec xr = ref.at(t_td);
    Eigen::Vector3d hip_W = xr.segment<3>(0) + rot_z(xr[5], ph.hip_B[leg]);
    Eigen::Vector3d step = hip_W + 0.5 * t_stance * xr.segment<3>(6) + std::sqrt(kHeight / ph.gravity) * v_err;
    step.z() = ph.ground_z;
    return step;
  };
  p.p_foot0_W.resize(L);
  for (int i = 0; i < L; ++i) {
    if (p.foot_planted[i]) {
      // Touched down phase * period ago (the stand's feet are under the hips).
      const double t_td = gait->is_static() ? 0.0 : -phase(i, 0.0) * period;
      Eigen::Vector3d f = footstep(i, t_td);
      if (gait->is_static()) f = x0.segment<3>(0) + rot_z(x0[5], ph.hip_B[i]);
      f.z() = ph.ground_z;
      p.p_foot0_W[i] = f;
    } else {
      Eigen::Vector3d f = x0.segment<3>(0) + rot_z(x0[5], ph.hip_B[i]);
      f.z() = ph.ground_z + 0.05;  // in the air
      p.p_foot0_W[i] = f;
    }
  }

  p.x_ref.resize(N);
  for (int k = 0; k < N; ++k) p.x_ref[k] = ref.at(t_start[k + 1]);
  // World-frame foot references carried through stance; in swing, the next touchdown point.
  p.p_foot_ref_W.assign(N, std::vector<Eigen::Vector3d>(L));
  for (int i = 0; i < L; ++i) {
    int k = 0;
    while (k < N) {
      if (p.contact[k][i]) {
        Eigen::Vector3d f = (k == 0 && p.foot_planted[i]) ? p.p_foot0_W[i] : footstep(i, t_start[k]);
        while (k < N && p.contact[k][i]) p.p_foot_ref_W[k++][i] = f;
      } else {
        int k2 = k;
        while (k2 < N && !p.contact[k2][i]) ++k2;
        const Eigen::Vector3d f = footstep(i, t_start[k2]);
        for (; k < k2; ++k) p.p_foot_ref_W[k][i] = f;
      }
    }
  }
  // Impulse scaling: a stance leg carries m g / (switching_phase * legs) so that the cycle average is m g.
  const double sw = gait->is_static() ? 1.0 : gait->switching_phase;
  const double fz = std::min(ph.mass * ph.gravity / (sw * L), 0.9 * ph.f_z_max);
  p.f_ref_W.assign(N, std::vector<Eigen::Vector3d>(L, Eigen::Vector3d::Zero()));
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < L; ++i)
      if (p.contact[k][i]) p.f_ref_W[k][i] = Eigen::Vector3d(0.0, 0.0, fz);

  StateVec Q;
  Q << 5, 5, 50, 10, 10, 5, 2, 2, 2, 0.5, 0.5, 0.5;
  p.weights.Q = Q;
  p.weights.R_foot = Eigen::Vector3d(20.0, 20.0, 1.0);
  p.weights.R_force = Eigen::Vector3d::Constant(1e-3);
  return inst;
}

}  // namespace cheetah::rpc::bench
