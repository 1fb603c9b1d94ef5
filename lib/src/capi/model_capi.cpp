// C API shim of the robot model and per-leg kinematics (lib/include/cheetahrpc/model.h).
#include <cstring>
#include <fstream>
#include <string>

#include "capi/capi_util.h"
#include "cheetahrpc/model.h"
#include "model/robot_model.h"

struct cheetah_model : cheetah::capi::HandleBase {
  cheetah::RobotModel model;
};

namespace {

using cheetah::capi::guarded;
using cheetah::capi::require;
using cheetah::capi::require_finite;
using cheetah::capi::require_not_null;

const cheetah::LegParams& leg_of(const cheetah_model* h, int leg) {
  require(leg >= 0 && leg < h->model.num_legs(), CHEETAH_ERR_INVALID_ARGUMENT,
          "leg " + std::to_string(leg) + " out of range [0, " + std::to_string(h->model.num_legs()) + ")");
  return h->model.legs[static_cast<std::size_t>(leg)];
}

Eigen::Vector3d vec3_in(const double* v, const char* name) {
  require_not_null(v, name);
  require_finite(v, 3, name);
  return {v[0], v[1], v[2]};
}

void vec3_out(const Eigen::Vector3d& v, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

void mat3_out(const Eigen::Matrix3d& m, double* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = m(r, c);
}

void copy_message(const std::string& msg, char* err, size_t errlen) {
  if (!err || errlen == 0) return;
  const size_t n = msg.size() < errlen - 1 ? msg.size() : errlen - 1;
  std::memcpy(err, msg.data(), n);
  err[n] = '\0';
}

// Runs a call on a handle: NULL handle refused, the rest guarded with the handle's message slot.
template <class Body>
cheetah_status on_handle(cheetah_model* h, Body&& body) noexcept {
  if (!h) return CHEETAH_ERR_NULL_ARGUMENT;
  return guarded(h, [&] {
    body();
    return CHEETAH_OK;
  });
}

}  // namespace

extern "C" {

CHEETAH_API cheetah_status cheetah_model_load_ex(const char* path, cheetah_model** out, char* err,
                                                 size_t errlen) {
  cheetah::capi::HandleBase scratch;  // holds the message until it is copied out
  if (out) *out = nullptr;
  const cheetah_status s = guarded(&scratch, [&] {
    require_not_null(out, "out");
    require_not_null(path, "path");
    require(err != nullptr || errlen == 0, CHEETAH_ERR_NULL_ARGUMENT, "err is NULL but errlen is not 0");
    // Tell an unreadable file from a malformed one.
    if (!std::ifstream(path).good())
      throw cheetah::capi::StatusError(CHEETAH_ERR_FILE, std::string(path) + ": cannot open robot file");
    auto* h = new cheetah_model;
    try {
      h->model = cheetah::load_robot_model(path);
    } catch (...) {
      delete h;
      throw;
    }
    *out = h;
    return CHEETAH_OK;
  });
  copy_message(s == CHEETAH_OK ? std::string() : scratch.last_error, err, errlen);
  return s;
}

CHEETAH_API cheetah_status cheetah_model_load(const char* path, cheetah_model** out) {
  return cheetah_model_load_ex(path, out, nullptr, 0);
}

CHEETAH_API void cheetah_model_destroy(cheetah_model* model) { delete model; }

CHEETAH_API const char* cheetah_model_last_error(const cheetah_model* model) {
  return model ? model->last_error.c_str() : "model handle is NULL";
}

CHEETAH_API cheetah_status cheetah_model_name(cheetah_model* model, const char** out_name) {
  return on_handle(model, [&] {
    require_not_null(out_name, "out_name");
    *out_name = model->model.name.c_str();
  });
}

CHEETAH_API cheetah_status cheetah_model_num_legs(cheetah_model* model, int* out_num_legs) {
  return on_handle(model, [&] {
    require_not_null(out_num_legs, "out_num_legs");
    *out_num_legs = model->model.num_legs();
  });
}

CHEETAH_API cheetah_status cheetah_model_leg_name(cheetah_model* model, int leg, const char** out_name) {
  return on_handle(model, [&] {
    require_not_null(out_name, "out_name");
    *out_name = leg_of(model, leg).name.c_str();
  });
}

CHEETAH_API cheetah_status cheetah_model_mass(cheetah_model* model, double* out_mass_kg) {
  return on_handle(model, [&] {
    require_not_null(out_mass_kg, "out_mass_kg");
    *out_mass_kg = model->model.mass;
  });
}

CHEETAH_API cheetah_status cheetah_model_inertia(cheetah_model* model, double out_inertia_B[9]) {
  return on_handle(model, [&] {
    require_not_null(out_inertia_B, "out_inertia_B");
    mat3_out(model->model.inertia_B, out_inertia_B);
  });
}

CHEETAH_API cheetah_status cheetah_model_hip_position(cheetah_model* model, int leg, double out_p_B[3]) {
  return on_handle(model, [&] {
    require_not_null(out_p_B, "out_p_B");
    vec3_out(leg_of(model, leg).hip_B, out_p_B);
  });
}

CHEETAH_API cheetah_status cheetah_model_nominal_height(cheetah_model* model, double* out_height_m) {
  return on_handle(model, [&] {
    require_not_null(out_height_m, "out_height_m");
    *out_height_m = model->model.nominal_body_height;
  });
}

CHEETAH_API cheetah_status cheetah_model_stand_angles(cheetah_model* model, int leg, double out_q[3]) {
  return on_handle(model, [&] {
    require_not_null(out_q, "out_q");
    vec3_out(leg_of(model, leg).q_stand, out_q);
  });
}

CHEETAH_API cheetah_status cheetah_model_joint_limits(cheetah_model* model, int leg, double out_q_min[3],
                                                      double out_q_max[3]) {
  return on_handle(model, [&] {
    require_not_null(out_q_min, "out_q_min");
    require_not_null(out_q_max, "out_q_max");
    const cheetah::LegParams& L = leg_of(model, leg);
    vec3_out(L.q_min, out_q_min);
    vec3_out(L.q_max, out_q_max);
  });
}

CHEETAH_API cheetah_status cheetah_model_torque_limits(cheetah_model* model, int leg, double out_tau_max[3]) {
  return on_handle(model, [&] {
    require_not_null(out_tau_max, "out_tau_max");
    vec3_out(leg_of(model, leg).tau_max, out_tau_max);
  });
}

CHEETAH_API cheetah_status cheetah_model_foot_position_body(cheetah_model* model, int leg, const double q[3],
                                                            double out_p_B[3]) {
  return on_handle(model, [&] {
    const cheetah::LegParams& L = leg_of(model, leg);
    const Eigen::Vector3d qv = vec3_in(q, "q");
    require_not_null(out_p_B, "out_p_B");
    vec3_out(cheetah::foot_position_body(L, qv), out_p_B);
  });
}

CHEETAH_API cheetah_status cheetah_model_foot_position_hip(cheetah_model* model, int leg, const double q[3],
                                                           double out_p_hip[3]) {
  return on_handle(model, [&] {
    const cheetah::LegParams& L = leg_of(model, leg);
    const Eigen::Vector3d qv = vec3_in(q, "q");
    require_not_null(out_p_hip, "out_p_hip");
    vec3_out(cheetah::foot_position_hip(L, qv), out_p_hip);
  });
}

CHEETAH_API cheetah_status cheetah_model_foot_jacobian(cheetah_model* model, int leg, const double q[3],
                                                       double out_J[9]) {
  return on_handle(model, [&] {
    const cheetah::LegParams& L = leg_of(model, leg);
    const Eigen::Vector3d qv = vec3_in(q, "q");
    require_not_null(out_J, "out_J");
    mat3_out(cheetah::foot_jacobian(L, qv), out_J);
  });
}

CHEETAH_API cheetah_status cheetah_model_foot_jdot_qdot(cheetah_model* model, int leg, const double q[3],
                                                        const double qd[3], double out_a[3]) {
  return on_handle(model, [&] {
    const cheetah::LegParams& L = leg_of(model, leg);
    const Eigen::Vector3d qv = vec3_in(q, "q");
    const Eigen::Vector3d qdv = vec3_in(qd, "qd");
    require_not_null(out_a, "out_a");
    vec3_out(cheetah::foot_jdot_qdot(L, qv, qdv), out_a);
  });
}

CHEETAH_API cheetah_status cheetah_model_leg_mass_matrix(cheetah_model* model, int leg, const double q[3],
                                                         double out_M[9]) {
  return on_handle(model, [&] {
    const cheetah::LegParams& L = leg_of(model, leg);
    const Eigen::Vector3d qv = vec3_in(q, "q");
    require_not_null(out_M, "out_M");
    mat3_out(cheetah::leg_mass_matrix(L, qv), out_M);
  });
}

CHEETAH_API cheetah_status cheetah_model_foot_op_space_inertia(cheetah_model* model, int leg, const double q[3],
                                                               double out_Lambda[9]) {
  return on_handle(model, [&] {
    const cheetah::LegParams& L = leg_of(model, leg);
    const Eigen::Vector3d qv = vec3_in(q, "q");
    require_not_null(out_Lambda, "out_Lambda");
    bool singular = false;
    const Eigen::Matrix3d lambda = cheetah::foot_op_space_inertia(L, qv, &singular);
    require(!singular && lambda.allFinite(), CHEETAH_ERR_INVALID_ARGUMENT,
            "singular leg configuration (straight knee): the operational-space inertia is unbounded");
    mat3_out(lambda, out_Lambda);
  });
}

CHEETAH_API cheetah_status cheetah_model_inverse_kinematics(cheetah_model* model, int leg, const double p_hip[3],
                                                            double out_q[3], int* out_reachable) {
  return on_handle(model, [&] {
    const cheetah::LegParams& L = leg_of(model, leg);
    const Eigen::Vector3d p = vec3_in(p_hip, "p_hip");
    require_not_null(out_q, "out_q");
    require_not_null(out_reachable, "out_reachable");
    Eigen::Vector3d q;
    const bool ok = cheetah::inverse_kinematics(L, p, &q);
    vec3_out(q, out_q);
    *out_reachable = ok ? 1 : 0;
  });
}

}  // extern "C"
