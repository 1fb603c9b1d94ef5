#include "estimation/estimator_config.h"

namespace cheetah {

StateEstimatorParams read_estimator_params(const config::Map& parent, const std::string& key) {
  StateEstimatorParams p;  // the defaults, overridden key by key
  const std::optional<config::Map> e =
      parent.optional_map(key, {"use_force_observer", "trust_zero_probability", "trust_full_probability",
                                "accel_compensation_tau", "orientation", "kalman", "contact", "events",
                                "force_observer"});
  if (!e) return p;
  const double big = 1e9;
  p.use_force_observer = e->flag("use_force_observer", p.use_force_observer);
  p.trust_zero_probability = e->number("trust_zero_probability", 0.0, 1.0, p.trust_zero_probability);
  p.trust_full_probability = e->number("trust_full_probability", 0.0, 1.0, p.trust_full_probability);
  if (p.trust_full_probability <= p.trust_zero_probability)
    e->fail("trust_full_probability", "expected a value above trust_zero_probability");
  p.accel_compensation_tau_s = e->number("accel_compensation_tau", 0.0, 10.0, p.accel_compensation_tau_s);

  if (const auto o = e->optional_map("orientation", {"kappa_ref", "bias_gain", "max_bias", "gravity",
                                                     "use_imu_quaternion"})) {
    OrientationFilterParams& q = p.orientation;
    q.kappa_ref = o->number("kappa_ref", 0.0, 1e3, q.kappa_ref);
    q.bias_gain = o->number("bias_gain", 0.0, 1e3, q.bias_gain);
    q.max_bias = o->number("max_bias", 0.0, 10.0, q.max_bias);
    q.gravity = o->number("gravity", 0.1, 100.0, q.gravity);
    q.use_imu_quaternion = o->flag("use_imu_quaternion", q.use_imu_quaternion);
  }
  if (const auto k = e->optional_map(
          "kalman", {"accel_noise", "position_process_noise", "foot_process_noise", "foot_position_noise",
                     "foot_velocity_noise", "foot_height_noise", "swing_noise_scale", "ground_height",
                     "initial_position_sigma", "initial_velocity_sigma", "gravity"})) {
    PositionVelocityKFParams& f = p.kf;
    f.accel_noise = k->number("accel_noise", 0.0, big, f.accel_noise);
    f.position_process_noise = k->number("position_process_noise", 0.0, big, f.position_process_noise);
    f.foot_process_noise = k->number("foot_process_noise", 0.0, big, f.foot_process_noise);
    f.foot_position_noise = k->number("foot_position_noise", 1e-12, big, f.foot_position_noise);
    f.foot_velocity_noise = k->number("foot_velocity_noise", 1e-12, big, f.foot_velocity_noise);
    f.foot_height_noise = k->number("foot_height_noise", 1e-12, big, f.foot_height_noise);
    f.swing_noise_scale = k->number("swing_noise_scale", 1.0, 1e12, f.swing_noise_scale);
    f.ground_height = k->number("ground_height", -100.0, 100.0, f.ground_height);
    f.initial_position_sigma = k->number("initial_position_sigma", 0.0, big, f.initial_position_sigma);
    f.initial_velocity_sigma = k->number("initial_velocity_sigma", 0.0, big, f.initial_velocity_sigma);
    f.gravity = k->number("gravity", 0.1, 100.0, f.gravity);
  }
  if (const auto c = e->optional_map("contact", {"phase", "sigma_phase", "mu_zg", "sigma_zg", "sigma_pz", "mu_fc",
                                                 "sigma_fc", "sigma_fz", "threshold"})) {
    ContactEstimatorParams& ce = p.contact;
    if (const auto ph = c->optional_map("phase", {"mu_c0", "sigma_c0", "mu_c1", "sigma_c1", "mu_cb0", "sigma_cb0",
                                                  "mu_cb1", "sigma_cb1"})) {
      PhaseContactModel& m = ce.phase;
      m.mu_c0 = ph->number("mu_c0", 0.0, 1.0, m.mu_c0);
      m.sigma_c0 = ph->number("sigma_c0", 1e-6, 10.0, m.sigma_c0);
      m.mu_c1 = ph->number("mu_c1", 0.0, 1.0, m.mu_c1);
      m.sigma_c1 = ph->number("sigma_c1", 1e-6, 10.0, m.sigma_c1);
      m.mu_cb0 = ph->number("mu_cb0", 0.0, 1.0, m.mu_cb0);
      m.sigma_cb0 = ph->number("sigma_cb0", 1e-6, 10.0, m.sigma_cb0);
      m.mu_cb1 = ph->number("mu_cb1", 0.0, 1.0, m.mu_cb1);
      m.sigma_cb1 = ph->number("sigma_cb1", 1e-6, 10.0, m.sigma_cb1);
    }
    ce.sigma_phase = c->number("sigma_phase", 1e-6, 100.0, ce.sigma_phase);
    ce.mu_zg = c->number("mu_zg", -1.0, 1.0, ce.mu_zg);
    ce.sigma_zg = c->number("sigma_zg", 1e-6, 10.0, ce.sigma_zg);
    ce.sigma_pz = c->number("sigma_pz", 1e-6, 100.0, ce.sigma_pz);
    ce.mu_fc = c->number("mu_fc", 0.0, 1e4, ce.mu_fc);
    ce.sigma_fc = c->number("sigma_fc", 1e-6, 1e4, ce.sigma_fc);
    ce.sigma_fz = c->number("sigma_fz", 1e-6, 100.0, ce.sigma_fz);
    ce.threshold = c->number("threshold", 0.0, 1.0, ce.threshold);
  }
  if (const auto ev = e->optional_map("events", {"early_min_swing_subphase", "late_grace"})) {
    p.events.early_min_swing_subphase =
        ev->number("early_min_swing_subphase", 0.0, 1.0, p.events.early_min_swing_subphase);
    p.events.late_grace_s = ev->number("late_grace", 0.0, 10.0, p.events.late_grace_s);
  }
  if (const auto fo = e->optional_map("force_observer", {"gain", "friction_speed"})) {
    p.force_observer.gain = fo->number("gain", 0.0, 1e4, p.force_observer.gain);
    p.force_observer.friction_speed_rad_s =
        fo->number("friction_speed", 1e-9, 1e3, p.force_observer.friction_speed_rad_s);
  }
  return p;
}

}  // namespace cheetah
