// C API shim of the gait table and scheduler (lib/include/cheetahrpc/gait.h).
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "capi/capi_util.h"
#include "cheetahrpc/gait.h"
#include "gait/gait_scheduler.h"

struct cheetah_gait : cheetah::capi::HandleBase {
  std::unique_ptr<cheetah::GaitScheduler> scheduler;
};

namespace {

using cheetah::capi::guarded;
using cheetah::capi::require;
using cheetah::capi::require_finite;
using cheetah::capi::require_not_null;
using cheetah::capi::StatusError;

void table_entry(const cheetah::GaitDef& g, cheetah_gait_def* out) {
  out->name = g.name();
  out->period_s = g.period_s;
  out->switching_phase = g.switching_phase;
  out->num_legs = g.num_legs;
  for (int i = 0; i < CHEETAH_NUM_LEGS_MAX; ++i) out->offset[i] = i < out->num_legs ? g.offset[i] : 0.0;
}

// A call on a handle: NULL refused; the scheduler's std::invalid_argument / out_of_range are argument errors.
template <class Body>
cheetah_status on_handle(cheetah_gait* h, Body&& body) noexcept {
  if (!h) return CHEETAH_ERR_NULL_ARGUMENT;
  return guarded(h, [&] {
    try {
      body(*h->scheduler);
    } catch (const std::logic_error& e) {
      throw StatusError(CHEETAH_ERR_INVALID_ARGUMENT, e.what());
    }
    return CHEETAH_OK;
  });
}

void require_leg(const cheetah::GaitScheduler& s, int leg) {
  require(leg >= 0 && leg < s.num_legs(), CHEETAH_ERR_INVALID_ARGUMENT,
          "leg " + std::to_string(leg) + " out of range [0, " + std::to_string(s.num_legs()) + ")");
}

void require_time_ahead(double t) {
  require_finite(&t, 1, "t_ahead_s");
  require(t >= 0.0, CHEETAH_ERR_INVALID_ARGUMENT, "t_ahead_s must be >= 0");
}

}  // namespace

extern "C" {

CHEETAH_API cheetah_status cheetah_gait_table_size(int* out_count) {
  if (!out_count) return CHEETAH_ERR_NULL_ARGUMENT;
  *out_count = static_cast<int>(cheetah::standard_gaits().size());
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_gait_table_entry(int index, cheetah_gait_def* out) {
  if (!out) return CHEETAH_ERR_NULL_ARGUMENT;
  const auto& table = cheetah::standard_gaits();
  if (index < 0 || index >= static_cast<int>(table.size())) return CHEETAH_ERR_INVALID_ARGUMENT;
  table_entry(table[static_cast<std::size_t>(index)], out);
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_gait_table_find(const char* name, int* out_index) {
  if (!name || !out_index) return CHEETAH_ERR_NULL_ARGUMENT;
  const auto& table = cheetah::standard_gaits();
  for (std::size_t i = 0; i < table.size(); ++i)
    if (std::strcmp(table[i].name(), name) == 0) {
      *out_index = static_cast<int>(i);
      return CHEETAH_OK;
    }
  return CHEETAH_ERR_INVALID_ARGUMENT;
}

CHEETAH_API cheetah_status cheetah_gait_params_default(cheetah_gait_params* params) {
  if (!params) return CHEETAH_ERR_NULL_ARGUMENT;
  const cheetah::GaitSchedulerParams d;
  params->num_legs = 4;
  params->max_phase_correction = d.max_phase_correction;
  params->phase_correction_gain = d.phase_correction_gain;
  params->alpha_max_rad = d.alpha_max_rad;
  params->period_min_s = d.period_min_s;
  params->period_max_s = d.period_max_s;
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_gait_create(const cheetah_gait_params* params, cheetah_gait** out) {
  if (!out) return CHEETAH_ERR_NULL_ARGUMENT;
  *out = nullptr;
  cheetah_gait_params p;
  cheetah_gait_params_default(&p);
  if (params) p = *params;
  const double v[] = {p.max_phase_correction, p.phase_correction_gain, p.alpha_max_rad, p.period_min_s,
                      p.period_max_s};
  for (double x : v)
    if (!std::isfinite(x)) return CHEETAH_ERR_NOT_FINITE;
  if (p.num_legs < 1 || p.num_legs > CHEETAH_NUM_LEGS_MAX || !(p.alpha_max_rad >= 0.0 && p.alpha_max_rad < M_PI_2))
    return CHEETAH_ERR_INVALID_ARGUMENT;
  cheetah::GaitSchedulerParams sp;
  sp.max_phase_correction = p.max_phase_correction;
  sp.phase_correction_gain = p.phase_correction_gain;
  sp.alpha_max_rad = p.alpha_max_rad;
  sp.period_min_s = p.period_min_s;
  sp.period_max_s = p.period_max_s;
  try {
    auto h = std::make_unique<cheetah_gait>();
    h->scheduler = std::make_unique<cheetah::GaitScheduler>(p.num_legs, sp);
    *out = h.release();
    return CHEETAH_OK;
  } catch (const std::invalid_argument&) {
    return CHEETAH_ERR_INVALID_ARGUMENT;  // scheduler parameter checks (bounds, correction range)
  } catch (...) {
    return CHEETAH_ERR_INTERNAL;
  }
}

CHEETAH_API void cheetah_gait_destroy(cheetah_gait* gait) { delete gait; }

CHEETAH_API const char* cheetah_gait_last_error(const cheetah_gait* gait) {
  return gait ? gait->last_error.c_str() : "gait handle is NULL";
}

CHEETAH_API cheetah_status cheetah_gait_set(cheetah_gait* gait, const char* name) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_not_null(name, "name");
    require(s.set_gait(std::string(name)), CHEETAH_ERR_INVALID_ARGUMENT,
            std::string("unknown gait '") + name +
                "' (stand, amble, walking_trot, trot, running_trot, pace, bound, rotary_gallop, pronk)");
  });
}

CHEETAH_API cheetah_status cheetah_gait_set_custom(cheetah_gait* gait, const cheetah_gait_def* def) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_not_null(def, "def");
    require(def->num_legs == s.num_legs(), CHEETAH_ERR_INVALID_ARGUMENT,
            "def->num_legs is " + std::to_string(def->num_legs) + ", the scheduler has " +
                std::to_string(s.num_legs()));
    require_finite(&def->switching_phase, 1, "def->switching_phase");
    require_finite(def->offset, static_cast<std::size_t>(def->num_legs), "def->offset");
    require(!std::isnan(def->period_s) && def->period_s != -std::numeric_limits<double>::infinity(),
            CHEETAH_ERR_NOT_FINITE, "def->period_s must be finite or +INFINITY");
    cheetah::GaitDef g;
    g.id = cheetah::GaitId::kCustom;  // reported as "custom" whatever def->name says
    g.period_s = def->period_s;
    g.switching_phase = def->switching_phase;
    g.num_legs = def->num_legs;
    for (int i = 0; i < def->num_legs; ++i) g.offset[static_cast<std::size_t>(i)] = def->offset[i];
    s.set_gait(g);  // range checks throw std::invalid_argument
  });
}

CHEETAH_API cheetah_status cheetah_gait_set_period(cheetah_gait* gait, double period_s, int clamp) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_finite(&period_s, 1, "period_s");
    s.set_period(period_s, clamp != 0);
  });
}

CHEETAH_API cheetah_status cheetah_gait_adapted_period(cheetah_gait* gait, double height_m, const double v_xy_W[2],
                                                       double yaw_rate, const double* r_xy_legs,
                                                       double swing_time_s, double* out_period_s) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_not_null(v_xy_W, "v_xy_W");
    require_not_null(out_period_s, "out_period_s");
    const double scalars[] = {height_m, yaw_rate, swing_time_s};
    require_finite(scalars, 3, "height_m, yaw_rate, swing_time_s");
    require_finite(v_xy_W, 2, "v_xy_W");
    if (r_xy_legs) require_finite(r_xy_legs, 2 * static_cast<std::size_t>(s.num_legs()), "r_xy_legs");
    require(height_m >= 0.0 && swing_time_s >= 0.0, CHEETAH_ERR_INVALID_ARGUMENT,
            "height_m and swing_time_s must be >= 0");
    *out_period_s = s.adapted_period(height_m, v_xy_W, yaw_rate, r_xy_legs, swing_time_s);
  });
}

CHEETAH_API cheetah_status cheetah_gait_update(cheetah_gait* gait, double dt) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_finite(&dt, 1, "dt");
    require(dt >= 0.0, CHEETAH_ERR_INVALID_ARGUMENT, "dt must be >= 0");
    s.update(dt);
  });
}

CHEETAH_API cheetah_status cheetah_gait_current(cheetah_gait* gait, const char** out_name, double* out_period_s,
                                                double* out_overall_phase) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    if (out_name) *out_name = s.gait().name();
    if (out_period_s) *out_period_s = s.period_s();
    if (out_overall_phase) *out_overall_phase = s.overall_phase();
  });
}

CHEETAH_API cheetah_status cheetah_gait_leg(cheetah_gait* gait, int leg, cheetah_gait_leg_state* out) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_not_null(out, "out");
    require_leg(s, leg);
    const cheetah::LegSchedule l = s.leg(leg);
    out->stance = l.stance ? 1 : 0;
    out->phase = l.phase;
    out->subphase = l.subphase;
    out->switching_phase = l.switching_phase;
    out->time_remaining_s = l.time_remaining_s;
    out->stance_duration_s = l.stance_duration_s;
    out->swing_duration_s = l.swing_duration_s;
  });
}

CHEETAH_API cheetah_status cheetah_gait_contact_at(cheetah_gait* gait, int leg, double t_ahead_s, int* out_contact) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_not_null(out_contact, "out_contact");
    require_leg(s, leg);
    require_time_ahead(t_ahead_s);
    *out_contact = s.contact_at(t_ahead_s, leg) ? 1 : 0;
  });
}

CHEETAH_API cheetah_status cheetah_gait_phase_at(cheetah_gait* gait, int leg, double t_ahead_s, double* out_phase) {
  return on_handle(gait, [&](cheetah::GaitScheduler& s) {
    require_not_null(out_phase, "out_phase");
    require_leg(s, leg);
    require_time_ahead(t_ahead_s);
    *out_phase = s.phase_at(t_ahead_s, leg);
  });
}

}  // extern "C"
