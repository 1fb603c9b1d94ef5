// C API shim of the state estimator (lib/include/cheetahrpc/estimation.h).
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "capi/capi_util.h"
#include "capi/capi_convert.h"
#include "cheetahrpc/estimation.h"
#include "estimation/state_estimator.h"

struct cheetah_estimator : cheetah::capi::HandleBase {
  cheetah::RobotModel model;                        // before the estimator, which keeps a reference
  std::unique_ptr<cheetah::StateEstimator> estimator;
};

namespace {

using cheetah::capi::guarded;
using cheetah::capi::require;
using cheetah::capi::require_finite;
using cheetah::capi::require_not_null;
using cheetah::capi::StatusError;
constexpr int kLegs = CHEETAH_ESTIMATOR_LEGS;

void require_positive(double v, const char* name) {
  require(v > 0.0, CHEETAH_ERR_INVALID_ARGUMENT, std::string(name) + " must be > 0");
}
void require_non_negative(double v, const char* name) {
  require(v >= 0.0, CHEETAH_ERR_INVALID_ARGUMENT, std::string(name) + " must be >= 0");
}

// Checks the C parameters and converts them (every number finite, ranges as the header says).
cheetah::StateEstimatorParams convert(const cheetah_estimator_params& c) {
  const struct {
    double v;
    const char* name;
  } all[] = {{c.kappa_ref, "kappa_ref"}, {c.bias_gain, "bias_gain"}, {c.max_gyro_bias, "max_gyro_bias"},
             {c.accel_compensation_tau_s, "accel_compensation_tau_s"}, {c.accel_noise, "accel_noise"},
             {c.position_process_noise, "position_process_noise"}, {c.foot_process_noise, "foot_process_noise"},
             {c.foot_position_noise, "foot_position_noise"}, {c.foot_velocity_noise, "foot_velocity_noise"},
             {c.foot_height_noise, "foot_height_noise"}, {c.swing_noise_scale, "swing_noise_scale"},
             {c.ground_height, "ground_height"}, {c.trust_zero_probability, "trust_zero_probability"},
             {c.trust_full_probability, "trust_full_probability"}, {c.mu_c0, "mu_c0"}, {c.sigma_c0, "sigma_c0"},
             {c.mu_c1, "mu_c1"}, {c.sigma_c1, "sigma_c1"}, {c.mu_cb0, "mu_cb0"}, {c.sigma_cb0, "sigma_cb0"},
             {c.mu_cb1, "mu_cb1"}, {c.sigma_cb1, "sigma_cb1"}, {c.sigma_phase, "sigma_phase"}, {c.mu_zg, "mu_zg"},
             {c.sigma_zg, "sigma_zg"}, {c.sigma_pz, "sigma_pz"}, {c.mu_fc, "mu_fc"}, {c.sigma_fc, "sigma_fc"},
             {c.sigma_fz, "sigma_fz"}, {c.contact_threshold, "contact_threshold"},
             {c.force_observer_gain, "force_observer_gain"},
             {c.early_min_swing_subphase, "early_min_swing_subphase"}, {c.late_grace_s, "late_grace_s"}};
  for (const auto& a : all) require_finite(&a.v, 1, a.name);
  require_positive(c.kappa_ref, "kappa_ref");
  require_non_negative(c.bias_gain, "bias_gain");
  require_non_negative(c.max_gyro_bias, "max_gyro_bias");
  require_non_negative(c.accel_compensation_tau_s, "accel_compensation_tau_s");
  const double noises[] = {c.accel_noise, c.position_process_noise, c.foot_process_noise, c.foot_position_noise,
                           c.foot_velocity_noise, c.foot_height_noise};
  for (double n : noises) require_positive(n, "every Kalman filter noise");
  require_non_negative(c.swing_noise_scale, "swing_noise_scale");
  require(c.trust_zero_probability >= 0.0 && c.trust_zero_probability <= c.trust_full_probability &&
              c.trust_full_probability <= 1.0,
          CHEETAH_ERR_INVALID_ARGUMENT, "need 0 <= trust_zero_probability <= trust_full_probability <= 1");
  const double sigmas[] = {c.sigma_c0, c.sigma_c1, c.sigma_cb0, c.sigma_cb1, c.sigma_phase,
                           c.sigma_zg, c.sigma_pz, c.sigma_fc, c.sigma_fz};
  for (double s : sigmas) require_positive(s, "every contact model sigma");
  require(c.contact_threshold > 0.0 && c.contact_threshold < 1.0, CHEETAH_ERR_INVALID_ARGUMENT,
          "contact_threshold must be in (0, 1)");
  require_positive(c.force_observer_gain, "force_observer_gain");
  require(c.early_min_swing_subphase >= 0.0 && c.early_min_swing_subphase <= 1.0, CHEETAH_ERR_INVALID_ARGUMENT,
          "early_min_swing_subphase must be in [0, 1]");
  require_non_negative(c.late_grace_s, "late_grace_s");

  cheetah::StateEstimatorParams p;
  p.orientation.use_imu_quaternion = c.use_imu_quaternion != 0;
  p.orientation.kappa_ref = c.kappa_ref;
  p.orientation.bias_gain = c.bias_gain;
  p.orientation.max_bias = c.max_gyro_bias;
  p.accel_compensation_tau_s = c.accel_compensation_tau_s;
  p.kf.accel_noise = c.accel_noise;
  p.kf.position_process_noise = c.position_process_noise;
  p.kf.foot_process_noise = c.foot_process_noise;
  p.kf.foot_position_noise = c.foot_position_noise;
  p.kf.foot_velocity_noise = c.foot_velocity_noise;
  p.kf.foot_height_noise = c.foot_height_noise;
  p.kf.swing_noise_scale = c.swing_noise_scale;
  p.kf.ground_height = c.ground_height;
  p.trust_zero_probability = c.trust_zero_probability;
  p.trust_full_probability = c.trust_full_probability;
  p.contact.phase = {c.mu_c0, c.sigma_c0, c.mu_c1, c.sigma_c1, c.mu_cb0, c.sigma_cb0, c.mu_cb1, c.sigma_cb1};
  p.contact.sigma_phase = c.sigma_phase;
  p.contact.mu_zg = c.mu_zg;
  p.contact.sigma_zg = c.sigma_zg;
  p.contact.sigma_pz = c.sigma_pz;
  p.contact.mu_fc = c.mu_fc;
  p.contact.sigma_fc = c.sigma_fc;
  p.contact.sigma_fz = c.sigma_fz;
  p.contact.threshold = c.contact_threshold;
  p.use_force_observer = c.use_force_observer != 0;
  p.force_observer.gain = c.force_observer_gain;
  p.events.early_min_swing_subphase = c.early_min_swing_subphase;
  p.events.late_grace_s = c.late_grace_s;
  return p;
}

Eigen::Quaterniond quat_in(const double* q, const char* name) {
  require_finite(q, 4, name);
  const Eigen::Quaterniond out(q[0], q[1], q[2], q[3]);
  require(out.norm() > 1e-6, CHEETAH_ERR_INVALID_ARGUMENT, std::string(name) + " has zero norm");
  return out.normalized();
}

template <class Body>
cheetah_status on_handle(cheetah_estimator* h, Body&& body) noexcept {
  if (!h) return CHEETAH_ERR_NULL_ARGUMENT;
  return guarded(h, [&] {
    body(*h->estimator);
    return CHEETAH_OK;
  });
}


}  // namespace

namespace cheetah::capi {

void estimate_to_c(const StateEstimate& s, cheetah_estimate* out) {
  out->quat_WB[0] = s.quat_WB.w();
  out->quat_WB[1] = s.quat_WB.x();
  out->quat_WB[2] = s.quat_WB.y();
  out->quat_WB[3] = s.quat_WB.z();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out->R_WB[3 * r + c] = s.R_WB(r, c);
    out->rpy[r] = s.rpy[r];
    out->omega_B[r] = s.omega_B[r];
    out->p_W[r] = s.p_W[r];
    out->v_W[r] = s.v_W[r];
  }
  for (int i = 0; i < kLegs; ++i) {
    for (int k = 0; k < 3; ++k) {
      out->foot_W[i][k] = s.foot_W[i][k];
      out->f_grf_W[i][k] = s.f_grf_W[i][k];
    }
    out->foot_height[i] = s.foot_height[i];
    out->contact_probability[i] = s.contact[i].probability;
    out->contact_prior[i] = s.contact[i].prior;
    out->contact_p_height[i] = s.contact[i].p_height;
    out->contact_p_force[i] = s.contact[i].p_force;
    out->contact[i] = s.contact[i].contact ? 1 : 0;
    out->event[i] = static_cast<int>(s.events[i].event);
    out->action[i] = static_cast<int>(s.events[i].action);
    out->use_for_force[i] = s.events[i].use_for_force ? 1 : 0;
    out->time_in_event_s[i] = s.events[i].time_in_event_s;
  }
}

}  // namespace cheetah::capi

extern "C" {

CHEETAH_API cheetah_status cheetah_estimator_params_default(cheetah_estimator_params* c) {
  if (!c) return CHEETAH_ERR_NULL_ARGUMENT;
  const cheetah::StateEstimatorParams p;
  c->robot_file = cheetah::capi::default_robot_file();
  c->use_imu_quaternion = p.orientation.use_imu_quaternion ? 1 : 0;
  c->kappa_ref = p.orientation.kappa_ref;
  c->bias_gain = p.orientation.bias_gain;
  c->max_gyro_bias = p.orientation.max_bias;
  c->accel_compensation_tau_s = p.accel_compensation_tau_s;
  c->accel_noise = p.kf.accel_noise;
  c->position_process_noise = p.kf.position_process_noise;
  c->foot_process_noise = p.kf.foot_process_noise;
  c->foot_position_noise = p.kf.foot_position_noise;
  c->foot_velocity_noise = p.kf.foot_velocity_noise;
  c->foot_height_noise = p.kf.foot_height_noise;
  c->swing_noise_scale = p.kf.swing_noise_scale;
  c->ground_height = p.kf.ground_height;
  c->trust_zero_probability = p.trust_zero_probability;
  c->trust_full_probability = p.trust_full_probability;
  c->mu_c0 = p.contact.phase.mu_c0;
  c->sigma_c0 = p.contact.phase.sigma_c0;
  c->mu_c1 = p.contact.phase.mu_c1;
  c->sigma_c1 = p.contact.phase.sigma_c1;
  c->mu_cb0 = p.contact.phase.mu_cb0;
  c->sigma_cb0 = p.contact.phase.sigma_cb0;
  c->mu_cb1 = p.contact.phase.mu_cb1;
  c->sigma_cb1 = p.contact.phase.sigma_cb1;
  c->sigma_phase = p.contact.sigma_phase;
  c->mu_zg = p.contact.mu_zg;
  c->sigma_zg = p.contact.sigma_zg;
  c->sigma_pz = p.contact.sigma_pz;
  c->mu_fc = p.contact.mu_fc;
  c->sigma_fc = p.contact.sigma_fc;
  c->sigma_fz = p.contact.sigma_fz;
  c->contact_threshold = p.contact.threshold;
  c->use_force_observer = p.use_force_observer ? 1 : 0;
  c->force_observer_gain = p.force_observer.gain;
  c->early_min_swing_subphase = p.events.early_min_swing_subphase;
  c->late_grace_s = p.events.late_grace_s;
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_estimator_input_default(cheetah_estimator_input* in) {
  if (!in) return CHEETAH_ERR_NULL_ARGUMENT;
  std::memset(in, 0, sizeof *in);
  in->dt = 0.001;
  in->accel_B[2] = 9.81;
  in->quat_WB_imu[0] = 1.0;
  for (int i = 0; i < kLegs; ++i) {
    in->scheduled_stance[i] = 1;
    in->subphase[i] = 0.5;
  }
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_estimator_create(const cheetah_estimator_params* params, cheetah_estimator** out,
                                                    char* err, size_t errlen) {
  if (out) *out = nullptr;
  return cheetah::capi::create_guarded(err, errlen, [&] {
    require_not_null(out, "out");
    cheetah_estimator_params c;
    cheetah_estimator_params_default(&c);
    if (params) c = *params;
    const char* robot = c.robot_file ? c.robot_file : cheetah::capi::default_robot_file();
    const cheetah::StateEstimatorParams p = convert(c);
    auto h = std::make_unique<cheetah_estimator>();
    h->model = cheetah::capi::load_robot_file(robot);
    require(h->model.num_legs() == kLegs, CHEETAH_ERR_INVALID_ARGUMENT,
            std::string(robot) + ": the estimator needs four legs, the robot has " +
                std::to_string(h->model.num_legs()));
    h->estimator = std::make_unique<cheetah::StateEstimator>(h->model, p);
    *out = h.release();
    return CHEETAH_OK;
  });
}

CHEETAH_API void cheetah_estimator_destroy(cheetah_estimator* estimator) { delete estimator; }

CHEETAH_API const char* cheetah_estimator_last_error(const cheetah_estimator* estimator) {
  return estimator ? estimator->last_error.c_str() : "estimator handle is NULL";
}

CHEETAH_API cheetah_status cheetah_estimator_reset(cheetah_estimator* estimator, const double p_W[3],
                                                   const double v_W[3], const double quat_WB[4],
                                                   const double accel_B[3]) {
  return on_handle(estimator, [&](cheetah::StateEstimator& e) {
    require_not_null(p_W, "p_W");
    require_not_null(v_W, "v_W");
    require(quat_WB || accel_B, CHEETAH_ERR_NULL_ARGUMENT, "give quat_WB or accel_B");
    require_finite(p_W, 3, "p_W");
    require_finite(v_W, 3, "v_W");
    Eigen::Quaterniond q;
    if (quat_WB) {
      q = quat_in(quat_WB, "quat_WB");
    } else {
      require_finite(accel_B, 3, "accel_B");
      cheetah::OrientationFilter level;
      require(level.reset_from_accel(Eigen::Vector3d(accel_B[0], accel_B[1], accel_B[2])),
              CHEETAH_ERR_INVALID_ARGUMENT, "accel_B is too small to give the gravity direction");
      q = level.quat_WB();
    }
    e.reset(Eigen::Vector3d(p_W[0], p_W[1], p_W[2]), Eigen::Vector3d(v_W[0], v_W[1], v_W[2]), q);
  });
}

CHEETAH_API cheetah_status cheetah_estimator_update(cheetah_estimator* estimator, const cheetah_estimator_input* in) {
  return on_handle(estimator, [&](cheetah::StateEstimator& e) {
    require_not_null(in, "in");
    require_finite(&in->dt, 1, "dt");
    require(in->dt > 0.0, CHEETAH_ERR_INVALID_ARGUMENT, "dt must be > 0");
    require_finite(in->gyro_B, 3, "gyro_B");
    require_finite(in->accel_B, 3, "accel_B");
    require_finite(in->q, 3 * kLegs, "q");
    require_finite(in->qd, 3 * kLegs, "qd");
    require_finite(in->tau, 3 * kLegs, "tau");
    require_finite(in->subphase, kLegs, "subphase");
    for (int i = 0; i < kLegs; ++i)
      require(in->subphase[i] >= 0.0 && in->subphase[i] <= 1.0, CHEETAH_ERR_INVALID_ARGUMENT,
              "subphase[" + std::to_string(i) + "] outside [0, 1]");
    cheetah::StateEstimatorInput x;
    x.dt = in->dt;
    x.omega_B = Eigen::Vector3d(in->gyro_B[0], in->gyro_B[1], in->gyro_B[2]);
    x.accel_B = Eigen::Vector3d(in->accel_B[0], in->accel_B[1], in->accel_B[2]);
    if (e.params().orientation.use_imu_quaternion) x.quat_WB_imu = quat_in(in->quat_WB_imu, "quat_WB_imu");
    for (int k = 0; k < 3 * kLegs; ++k) {
      x.q[k] = in->q[k];
      x.qd[k] = in->qd[k];
      x.tau[k] = in->tau[k];
    }
    for (int i = 0; i < kLegs; ++i) {
      x.scheduled_stance[i] = in->scheduled_stance[i] != 0;
      x.subphase[i] = in->subphase[i];
    }
    require(e.update(x), CHEETAH_ERR_INVALID_ARGUMENT,
            "the estimator refused the input (accelerometer reading or Kalman update unusable); estimate kept");
  });
}

CHEETAH_API cheetah_status cheetah_estimator_get(cheetah_estimator* estimator, cheetah_estimate* out) {
  return on_handle(estimator, [&](cheetah::StateEstimator& e) {
    require_not_null(out, "out");
    cheetah::capi::estimate_to_c(e.estimate(), out);
  });
}

CHEETAH_API cheetah_status cheetah_estimator_gyro_bias(cheetah_estimator* estimator, double out_bias_B[3]) {
  return on_handle(estimator, [&](cheetah::StateEstimator& e) {
    require_not_null(out_bias_B, "out_bias_B");
    for (int k = 0; k < 3; ++k) out_bias_B[k] = e.gyro_bias()[k];
  });
}

}  // extern "C"
