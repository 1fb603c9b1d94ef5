#include "rpc/segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cheetah::rpc {
namespace {

// Phases closer than this to a switching point are taken as at the switch (floating-point drift of the
// phase update Phi += dt / T_P would otherwise produce nanosecond segments).
constexpr double kPhaseEps = 1e-9;

double wrap01(double x) {
  double w = x - std::floor(x);
  if (w >= 1.0) w -= 1.0;
  return w;
}

}  // namespace

int Segmentation::num_switches() const {
  int n = 0;
  for (std::size_t k = 1; k < mode_switch.size(); ++k) n += mode_switch[k];
  return n;
}

std::vector<double> leg_phases(const GaitDef& gait, double phi0) {
  std::vector<double> out(static_cast<std::size_t>(gait.num_legs));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = wrap01(phi0 + gait.offset[i]);
  return out;
}

bool scheduled_stance(const GaitDef& gait, double leg_phase) {
  return gait.is_static() || leg_phase <= gait.switching_phase;
}

Segmentation segment_horizon(const GaitDef& gait, const std::vector<double>& leg_phase, double dt_nominal,
                             int num_segments) {
  Segmentation s;
  segment_horizon(gait, leg_phase, dt_nominal, num_segments, &s);
  return s;
}

void segment_horizon(const GaitDef& gait, const std::vector<double>& leg_phase, double dt_nominal,
                     int num_segments, Segmentation* out) {
  const int F = gait.num_legs;
  if (static_cast<int>(leg_phase.size()) != F)
    throw std::invalid_argument("segmentation: " + std::to_string(leg_phase.size()) + " leg phases for a gait of " +
                                std::to_string(F) + " legs");
  if (!(dt_nominal > 0.0) || !std::isfinite(dt_nominal))
    throw std::invalid_argument("segmentation: nominal timestep must be finite and > 0");
  if (num_segments < 1) throw std::invalid_argument("segmentation: need at least one segment");
  for (double ph : leg_phase)
    if (!std::isfinite(ph)) throw std::invalid_argument("segmentation: leg phase is not finite");
  const bool is_static = gait.is_static() || gait.switching_phase >= 1.0;
  if (!is_static && !(gait.period_s > 0.0)) throw std::invalid_argument("segmentation: gait period must be > 0");

  Segmentation& s = *out;
  s.dt.assign(num_segments, 0.0);
  s.contact.assign(num_segments, std::vector<uint8_t>(F, 0));
  s.flight.assign(num_segments, 0);
  s.mode_switch.assign(num_segments, 0);
  s.phase.assign(num_segments, std::vector<double>(F, 0.0));
  s.t_start.assign(num_segments, 0.0);

  std::vector<double> phi(F);
  for (int i = 0; i < F; ++i) phi[i] = wrap01(leg_phase[i]);
  const double Tp = gait.period_s, sw = gait.switching_phase;
  double t = 0.0;
  for (int k = 0; k < num_segments; ++k) {
    s.phase[k] = phi;
    s.t_start[k] = t;
    if (is_static) {
      for (int i = 0; i < F; ++i) s.contact[k][i] = 1;
      s.dt[k] = dt_nominal;
      t += dt_nominal;
      continue;
    }
    for (int i = 0; i < F; ++i)
      if (1.0 - phi[i] < kPhaseEps) phi[i] = 0.0;  // at the end of swing: the new stance starts now
    s.phase[k] = phi;
    int n_swing = 0;
    double dt_max = std::numeric_limits<double>::infinity();
    for (int i = 0; i < F; ++i) {
      double dt_switch;
      if (phi[i] < sw - kPhaseEps) {           // in contact until the switching phase
        s.contact[k][i] = 1;
        dt_switch = Tp * (sw - phi[i]);
      } else {                                 // in swing until the end of the cycle
        s.contact[k][i] = 0;
        dt_switch = Tp * (1.0 - phi[i]);
        ++n_swing;
      }
      if (dt_switch < dt_max) dt_max = dt_switch;
    }
    double dt;
    if (n_swing == F) {
      dt = dt_max;
      s.flight[k] = 1;
    } else if (dt_max < dt_nominal) {
      dt = dt_max;
    } else {
      dt = dt_max / std::round(dt_max / dt_nominal);
    }
    s.dt[k] = dt;
    s.mode_switch[k] = (k > 0 && s.contact[k] != s.contact[k - 1]) ? 1 : 0;
    t += dt;
    for (int i = 0; i < F; ++i) {
      double next = phi[i] + dt / Tp;
      // Snap to the switch points so that drift cannot create a spurious sliver segment.
      if (std::abs(next - sw) < kPhaseEps) next = sw;
      if (std::abs(next - 1.0) < kPhaseEps) next = 1.0;
      phi[i] = wrap01(next);
    }
  }
}

void clear_contact(Segmentation* s, int k, int leg) {
  const int N = s->num_segments();
  if (k < 0 || k >= N || leg < 0 || leg >= static_cast<int>(s->contact[k].size())) return;
  s->contact[k][leg] = 0;
  bool any = false;
  for (uint8_t c : s->contact[k]) any |= c != 0;
  s->flight[k] = any ? 0 : 1;
  for (int j = std::max(1, k); j <= std::min(N - 1, k + 1); ++j)
    s->mode_switch[j] = s->contact[j] != s->contact[j - 1] ? 1 : 0;
}

}  // namespace cheetah::rpc
