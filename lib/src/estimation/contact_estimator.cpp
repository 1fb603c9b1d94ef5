#include "estimation/contact_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cheetah {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
double erf_term(double num, double sigma) { return std::erf(num / (sigma * kSqrt2)); }

}  // namespace

double phase_contact_probability(const PhaseContactModel& m, bool s, double phi) {
  phi = std::clamp(phi, 0.0, 1.0);
  if (s) return 0.5 * (erf_term(phi - m.mu_c0, m.sigma_c0) + erf_term(m.mu_c1 - phi, m.sigma_c1));
  return 0.5 * (2.0 + erf_term(m.mu_cb0 - phi, m.sigma_cb0) + erf_term(phi - m.mu_cb1, m.sigma_cb1));
}

double height_contact_probability(const ContactEstimatorParams& p, double z) {
  return 0.5 * (1.0 + erf_term(p.mu_zg - z, p.sigma_zg));
}

double force_contact_probability(const ContactEstimatorParams& p, double fz) {
  return 0.5 * (1.0 + erf_term(fz - p.mu_fc, p.sigma_fc));
}

Eigen::Vector3d estimate_foot_force_W(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& tau,
                                      const Eigen::Matrix3d& R_WB) {
  // Solve J^T f_foot = tau in the damped least-squares sense, f_grf = -f_foot.
  const Eigen::Matrix3d J = foot_jacobian(leg, q);
  const double damping = 1e-9;  // [m^2]: only matters within ~1e-4 rad of a straight knee
  const Eigen::Matrix3d A = J * J.transpose() + damping * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d f_foot_B = A.ldlt().solve(J * tau);
  return -(R_WB * f_foot_B);
}

ContactEstimator::ContactEstimator(const ContactEstimatorParams& p) : params_(p) {
  const double s[] = {p.sigma_phase, p.sigma_zg, p.sigma_pz, p.sigma_fc, p.sigma_fz, p.phase.sigma_c0,
                      p.phase.sigma_c1, p.phase.sigma_cb0, p.phase.sigma_cb1};
  for (double v : s)
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument("ContactEstimatorParams: every sigma must be finite and > 0");
  if (!(p.threshold > 0.0 && p.threshold < 1.0))
    throw std::invalid_argument("ContactEstimatorParams: threshold must be in (0, 1)");
}

bool ContactEstimator::update_leg(bool scheduled_stance, double subphase, double foot_height_m, double f_z_N,
                                  ContactEstimate* out) const {
  const ContactEstimatorParams& p = params_;
  ContactEstimate e;
  // Predict (2.28-2.32): A = 0, B = I -> the prior, with covariance sigma_phase^2.
  e.prior = phase_contact_probability(p.phase, scheduled_stance, std::isfinite(subphase) ? subphase : 0.5);
  double num = e.prior / (p.sigma_phase * p.sigma_phase);
  double den = 1.0 / (p.sigma_phase * p.sigma_phase);
  bool all_used = std::isfinite(subphase);
  // Correct (2.33-2.38).
  if (std::isfinite(foot_height_m)) {
    e.p_height = height_contact_probability(p, foot_height_m);
    num += e.p_height / (p.sigma_pz * p.sigma_pz);
    den += 1.0 / (p.sigma_pz * p.sigma_pz);
  } else {
    all_used = false;
  }
  if (std::isfinite(f_z_N)) {
    e.p_force = force_contact_probability(p, f_z_N);
    num += e.p_force / (p.sigma_fz * p.sigma_fz);
    den += 1.0 / (p.sigma_fz * p.sigma_fz);
  } else {
    all_used = false;
  }
  e.probability = std::clamp(num / den, 0.0, 1.0);
  e.contact = e.probability > p.threshold;
  *out = e;
  return all_used;
}

}  // namespace cheetah
