// C API shim of leg control and swing trajectories (lib/include/cheetahrpc/legctl.h).
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "capi/capi_util.h"
#include "cheetahrpc/legctl.h"
#include "legctl/leg_controller.h"
#include "legctl/swing_trajectory.h"

struct cheetah_legctl : cheetah::capi::HandleBase {
  cheetah::RobotModel model;  // before the controller, which keeps a reference
  std::unique_ptr<cheetah::LegController> controller;
};

namespace {

using cheetah::capi::guarded;
using cheetah::capi::require;
using cheetah::capi::require_finite;
using cheetah::capi::require_not_null;
using cheetah::capi::StatusError;

// A C array of 3 as a vector; NULL gives NaN (the controller then sends the passive command).
Eigen::Vector3d vec3_or_nan(const double* v) {
  if (!v) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return {v[0], v[1], v[2]};
}


void command_out(const cheetah::LegCommand& c, cheetah_leg_command* out) {
  for (int j = 0; j < 3; ++j) {
    out->joint[j].q_des = c.joint[j].q_des;
    out->joint[j].qd_des = c.joint[j].qd_des;
    out->joint[j].kp = c.joint[j].kp;
    out->joint[j].kd = c.joint[j].kd;
    out->joint[j].tau_ff = c.joint[j].tau_ff;
    out->tau_unclamped[j] = c.tau_unclamped[j];
  }
  out->saturated = c.saturated ? 1 : 0;
  out->fault = c.fault ? 1 : 0;
}

}  // namespace

extern "C" {

CHEETAH_API cheetah_status cheetah_swing_sample(const double p0[3], const double pf[3], double apex_height_m,
                                                double duration_s, double s, double out_p[3], double out_v[3],
                                                double out_a[3]) {
  if (!p0 || !pf) return CHEETAH_ERR_NULL_ARGUMENT;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(p0[k]) || !std::isfinite(pf[k])) return CHEETAH_ERR_NOT_FINITE;
  if (!std::isfinite(apex_height_m) || !std::isfinite(duration_s) || !std::isfinite(s)) return CHEETAH_ERR_NOT_FINITE;
  if (apex_height_m < 0.0 || duration_s <= 0.0) return CHEETAH_ERR_INVALID_ARGUMENT;
  cheetah::SwingTrajectory traj;
  traj.set(Eigen::Vector3d(p0[0], p0[1], p0[2]), Eigen::Vector3d(pf[0], pf[1], pf[2]), apex_height_m, duration_s);
  const cheetah::SwingSample x = traj.at(s);
  for (int k = 0; k < 3; ++k) {
    if (out_p) out_p[k] = x.p[k];
    if (out_v) out_v[k] = x.v[k];
    if (out_a) out_a[k] = x.a[k];
  }
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_legctl_params_default(cheetah_legctl_params* c) {
  if (!c) return CHEETAH_ERR_NULL_ARGUMENT;
  const cheetah::LegControllerParams p;
  c->robot_file = cheetah::capi::default_robot_file();
  c->omega_swing = p.omega_swing;
  c->zeta_swing = p.zeta_swing;
  c->kp_joint_swing = p.kp_joint_swing;
  c->kd_joint_swing = p.kd_joint_swing;
  c->kd_joint_stance = p.kd_joint_stance;
  c->kd_safe = p.kd_safe;
  c->kp_max = p.kp_max;
  c->kd_max = p.kd_max;
  c->lambda_max_kg = p.lambda_max_kg;
  c->friction_speed_rad_s = p.friction_speed_rad_s;
  c->feedforward = p.feedforward ? 1 : 0;
  for (int k = 0; k < 3; ++k) c->gravity_W[k] = p.gravity_W[k];
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_legctl_create(const cheetah_legctl_params* params, cheetah_legctl** out,
                                                 char* err, size_t errlen) {
  if (out) *out = nullptr;
  return cheetah::capi::create_guarded(err, errlen, [&] {
    require_not_null(out, "out");
    cheetah_legctl_params c;
    cheetah_legctl_params_default(&c);
    if (params) c = *params;
    const double all[] = {c.omega_swing, c.zeta_swing, c.kp_joint_swing, c.kd_joint_swing, c.kd_joint_stance,
                          c.kd_safe, c.kp_max, c.kd_max, c.lambda_max_kg, c.friction_speed_rad_s,
                          c.gravity_W[0], c.gravity_W[1], c.gravity_W[2]};
    require_finite(all, sizeof all / sizeof all[0], "legctl params (omega_swing .. gravity_W)");
    cheetah::LegControllerParams p;
    p.omega_swing = c.omega_swing;
    p.zeta_swing = c.zeta_swing;
    p.kp_joint_swing = c.kp_joint_swing;
    p.kd_joint_swing = c.kd_joint_swing;
    p.kd_joint_stance = c.kd_joint_stance;
    p.kd_safe = c.kd_safe;
    p.kp_max = c.kp_max;
    p.kd_max = c.kd_max;
    p.lambda_max_kg = c.lambda_max_kg;
    p.friction_speed_rad_s = c.friction_speed_rad_s;
    p.feedforward = c.feedforward != 0;
    p.gravity_W = Eigen::Vector3d(c.gravity_W[0], c.gravity_W[1], c.gravity_W[2]);
    const char* robot = c.robot_file ? c.robot_file : cheetah::capi::default_robot_file();
    auto h = std::make_unique<cheetah_legctl>();
    h->model = cheetah::capi::load_robot_file(robot);
    h->controller = std::make_unique<cheetah::LegController>(h->model, p);
    *out = h.release();
    return CHEETAH_OK;
  });
}

CHEETAH_API void cheetah_legctl_destroy(cheetah_legctl* legctl) { delete legctl; }

CHEETAH_API const char* cheetah_legctl_last_error(const cheetah_legctl* legctl) {
  return legctl ? legctl->last_error.c_str() : "legctl handle is NULL";
}

CHEETAH_API cheetah_status cheetah_legctl_num_legs(cheetah_legctl* legctl, int* out_num_legs) {
  if (!legctl) return CHEETAH_ERR_NULL_ARGUMENT;
  return guarded(legctl, [&] {
    require_not_null(out_num_legs, "out_num_legs");
    *out_num_legs = legctl->model.num_legs();
    return CHEETAH_OK;
  });
}

CHEETAH_API cheetah_status cheetah_legctl_update_leg(cheetah_legctl* legctl, int leg,
                                                     const cheetah_leg_reference* ref, const double q[3],
                                                     const double qd[3], const double R_WB[9],
                                                     cheetah_leg_command* out) {
  if (!legctl) return CHEETAH_ERR_NULL_ARGUMENT;
  return guarded(legctl, [&] {
    require_not_null(out, "out");
    cheetah::LegController& lc = *legctl->controller;
    const Eigen::Vector3d qv = vec3_or_nan(q), qdv = vec3_or_nan(qd);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (R_WB)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = R_WB[3 * r + c];
    cheetah::LegReference r;
    const bool mode_ok = ref && ref->mode >= CHEETAH_LEG_MODE_PASSIVE && ref->mode <= CHEETAH_LEG_MODE_STANCE;
    if (mode_ok) {
      r.mode = static_cast<cheetah::LegMode>(ref->mode);
      for (int k = 0; k < 3; ++k) {
        r.p_ref_B[k] = ref->p_ref_B[k];
        r.v_ref_B[k] = ref->v_ref_B[k];
        r.a_ref_B[k] = ref->a_ref_B[k];
        r.f_grf_B[k] = ref->f_grf_B[k];
      }
    }
    cheetah::LegCommand cmd;
    const bool ok = lc.update_leg(leg, r, qv, qdv, R, &cmd);
    if (!mode_ok) cmd.fault = true;  // the passive command of r's default mode
    command_out(cmd, out);
    require(ref != nullptr, CHEETAH_ERR_NULL_ARGUMENT, "ref is NULL: passive damping command written");
    require(q != nullptr && qd != nullptr, CHEETAH_ERR_NULL_ARGUMENT,
            "q or qd is NULL: passive damping command written");
    require(mode_ok, CHEETAH_ERR_INVALID_ARGUMENT,
            "ref->mode " + std::to_string(ref->mode) + " unknown: passive damping command written");
    if (!ok) {
      const bool range = leg < 0 || leg >= legctl->model.num_legs();
      throw StatusError(range ? CHEETAH_ERR_INVALID_ARGUMENT : CHEETAH_ERR_NOT_FINITE, lc.last_error());
    }
    return CHEETAH_OK;
  });
}

}  // extern "C"
