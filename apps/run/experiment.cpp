#include "config/data_files.h"
#include "apps/run/experiment.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <fstream>
#include <limits>
#include <memory>

#include "apps/hw_bridge/actuator_path.h"
#include "control/locomotion_controller.h"
#include "control/safety_core.h"
#include "apps/run/io_record.h"
#include "heuristics/heuristic_params.h"
#include "heuristics/heuristics.h"
#include "model/robot_model.h"
#include "rpc/rpc_config.h"
#include "sim_ode/scenario.h"
#include "sim_ode/simulator.h"

namespace cheetah::run {
namespace {

// A name ("mini_cheetah") through the data search path; an explicit path as given (config/data_files.h).
std::string config_path(const std::string& name, const char* folder) { return config::find_data_file(folder, name); }

Eigen::Vector3d rpy_of(const Eigen::Vector4d& q_wxyz) {
  const Eigen::Quaterniond q(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

CommandStep command_at(const RunOptions& o, double t) {
  CommandStep c{0, o.vx, o.vy, o.yaw_rate};
  if (!o.timeline.empty()) {
    c = CommandStep{};
    for (const auto& s : o.timeline)
      if (t >= s.t_s) c = s;
  }
  return c;
}

void write_vec(std::ostream& os, const Eigen::Vector3d& v) {
  os << "[" << v.x() << "," << v.y() << "," << v.z() << "]";
}

// One arriving plan as a JSON line: time, scheduled stance, estimated feet, predicted CoM path and per segment
// its length, contacts, CoM-to-foot vectors r_W and foot positions p_W = CoM + r (thesis Fig. 5-9); the
// planned roll/pitch/yaw ("theta") and CoM velocity ("v_W") at every knot.
// The extraction's variables besides the plan (thesis 4.4-4.7, docs/extraction.md): what was commanded, where
// the gait cycle stood at knot 0, the robot's true state, and each leg's next planned touchdown relative to its
// hip in the heading frame.
struct PlanContext {
  double t_request = 0.0;
  Eigen::Vector3d cmd = Eigen::Vector3d::Zero();         // operator command (vx, vy, yaw rate), heading frame
  Eigen::Vector3d cmd_ramped = Eigen::Vector3d::Zero();  // the ramped command the RPC is given
  const char* gait = "";
  double period_s = 0.0;                                 // T_P (0 in a static gait)
  double phase = 0.0;                                    // overall gait phase Phi at knot 0, in [0, 1)
  Eigen::Vector3d p_W, rpy, v_W, omega_W;                // the simulated robot now (truth)
  const std::vector<Eigen::Vector3d>* hip_B = nullptr;   // the heuristics' hips (under a vertical leg), body frame
};

void write_plan_line(std::ostream& os, double t, const rpc::RpcPlan& p, const std::array<bool, 4>& stance,
                     const StateEstimate& est, const PlanContext& c) {
  os << "{\"t\":" << t << ",\"t_start\":" << p.t_start << ",\"t_request\":" << c.t_request
     << ",\"solve_ms\":" << p.solve_time_s * 1e3 << ",\"iterations\":" << p.iterations << ",\"cmd\":";
  write_vec(os, c.cmd);
  os << ",\"cmd_ramped\":";
  write_vec(os, c.cmd_ramped);
  os << ",\"gait\":\"" << c.gait << "\",\"period\":" << c.period_s << ",\"phase\":" << c.phase << ",\"truth\":{\"p_W\":";
  write_vec(os, c.p_W);
  os << ",\"rpy\":";
  write_vec(os, c.rpy);
  os << ",\"v_W\":";
  write_vec(os, c.v_W);
  os << ",\"omega_W\":";
  write_vec(os, c.omega_W);
  os << "},\"stance\":[";
  for (int i = 0; i < 4; ++i) os << (i ? "," : "") << (stance[i] ? 1 : 0);
  os << "],\"feet_W\":[";
  for (int i = 0; i < 4; ++i) {
    if (i) os << ",";
    write_vec(os, est.foot_W[i]);
  }
  // The plan's knots: CoM position, roll/pitch/yaw and CoM velocity (x = [p, Theta, pdot, Thetadot]).
  for (const auto& [key, offset] :
       {std::pair<const char*, int>{"com_W", 0}, {"theta", 3}, {"v_W", 6}, {"thetadot", 9}}) {
    os << "],\"" << key << "\":[";
    for (int k = 0; k <= p.num_segments; ++k) {
      if (k) os << ",";
      write_vec(os, p.x[k].segment<3>(offset));
    }
  }
  os << "],\"segments\":[";
  for (int k = 0; k < p.num_segments; ++k) {
    os << (k ? "," : "") << "{\"dt\":" << p.dt[k] << ",\"contact\":[";
    for (int i = 0; i < p.num_legs; ++i) os << (i ? "," : "") << static_cast<int>(p.contact[k][i]);
    os << "],\"r_W\":[";
    for (int i = 0; i < p.num_legs; ++i) {
      if (i) os << ",";
      write_vec(os, p.r_W[k][i]);
    }
    os << "],\"p_W\":[";
    for (int i = 0; i < p.num_legs; ++i) {
      if (i) os << ",";
      write_vec(os, p.x[k].head<3>() + p.r_W[k][i]);
    }
    os << "],\"f_W\":[";
    for (int i = 0; i < p.num_legs; ++i) {
      if (i) os << ",";
      write_vec(os, p.f_W[k][i]);
    }
    os << "]}";
  }
  // The hips at knot 0, and per leg the next touchdown in the horizon (the first contact segment after a
  // non-contact one, or after knot 0 for a leg not on the ground now): k, its time after t_start, and the foot
  // relative to the hip at that knot, rotated into the heading frame of that knot.
  const auto hip_W = [&](int k, int i) -> Eigen::Vector3d {
    return p.x[k].head<3>() + heuristics::rotation_rpy(p.x[k].segment<3>(3)) * c.hip_B->at(i);
  };
  const bool hips = c.hip_B && static_cast<int>(c.hip_B->size()) >= p.num_legs;
  os << "],\"hips_W\":[";
  for (int i = 0; hips && i < p.num_legs; ++i) {
    if (i) os << ",";
    write_vec(os, hip_W(0, i));
  }
  os << "],\"steps_H\":[";
  for (int i = 0; i < p.num_legs; ++i) {
    if (i) os << ",";
    int k_td = -1;
    double t_td = 0.0;
    for (int k = 0; k < p.num_segments && hips; t_td += p.dt[k], ++k)
      if (p.contact[k][i] && (k == 0 ? !stance[i] : !p.contact[k - 1][i])) {
        k_td = k;
        break;
      }
    if (k_td < 0) {
      os << "null";
      continue;
    }
    const Eigen::Vector3d foot = p.x[k_td].head<3>() + p.r_W[k_td][i];
    const Eigen::Vector3d r = heuristics::rotation_yaw(p.x[k_td][5]).transpose() * (foot - hip_W(k_td, i));
    os << "{\"k\":" << k_td << ",\"t\":" << t_td << ",\"r_hip_H\":";
    write_vec(os, r);
    os << "}";
  }
  os << "]}\n";
}

}  // namespace

ExperimentResult run_experiment(const RunOptions& o, const std::function<void(const TraceRow&)>& on_tick) {
  ExperimentResult res;
  try {
    const std::string robot_file = config_path(o.robot, "robots");
    const RobotModel robot = load_robot_model(robot_file);
    const std::string ctrl_file =
        config_path(o.controller_config.empty() ? robot.name : o.controller_config, "controller");
    control::ControllerConfig ccfg = control::load_controller_config(ctrl_file);
    if (!o.plan_tracking) ccfg.tracking = control::PlanTrackingGains{};  // all zero: off
    if (o.period_adaptation) ccfg.period_adaptation = *o.period_adaptation;
    if (o.adapt) {
      ccfg.adaptation.pitch = o.adapt->pitch;
      ccfg.adaptation.stepping = o.adapt->stepping;
    }
    rpc::RpcConfig rcfg = rpc::load_rpc_config(ccfg.rpc_config);
    for (const WeightOverride& w : o.weights)  // checked by parse_run_options
      rpc::set_rpc_weight(&rcfg.weights, w.name, Eigen::Vector3d(w.v[0], w.v[1], w.v[2]));
    if (!o.heuristics_file.empty()) ccfg.heuristics = config_path(o.heuristics_file, "heuristics");
    HeuristicParams hp = load_heuristic_params(ccfg.heuristics);
    if (!o.heuristics_file.empty() && hp.robot != robot.name)
      throw std::runtime_error("--heuristics-file: " + ccfg.heuristics + " is for robot '" + hp.robot +
                               "', the run's robot is '" + robot.name + "'");
    if (o.heuristics) hp.enabled = *o.heuristics;
    sim::Scenario scenario = sim::load_scenario(config_path(o.scenario.empty() ? o.terrain : o.scenario, "scenarios"));
    if (o.drop_m > 0.0) scenario.initial.drop_height_m = o.drop_m;

    sim::Simulator sim(robot, scenario, static_cast<uint64_t>(o.seed));
    hw::ActuatorPathOptions apo;
    apo.ideal = o.ideal_actuators;
    std::string why;
    const hw::ActuatorConfig actuators = hw::load_actuator_config(robot, apo.actuators);
    for (int l = 0; l < robot.num_legs(); ++l)
      if (!apo.ideal && !hw::motor_protocol_carries(robot.legs[l], l, actuators, &why)) {
        std::fprintf(stderr, "cheetah-run: %s (%s): ideal actuators instead of the leg boards\n", robot.name.c_str(),
                     why.c_str());
        apo.ideal = true;
      }
    hw::ActuatorPath path(robot, apo);

    const double fixed_latency_s = o.rpc_latency_ms >= 0 ? o.rpc_latency_ms * 1e-3 : -1.0;
    rpc::SolveTimeModel time_model;
    time_model.base_s = o.solve_model_base_ms * 1e-3;
    time_model.per_iteration_s = o.solve_model_per_iter_ms >= 0 ? o.solve_model_per_iter_ms * 1e-3 : -1.0;
    if (time_model.enabled() && !o.record_io.empty())
      throw std::runtime_error("--record-io with --rpc-solve-model: the C API replay has no solve-time model");
    control::SimulatedLatencyOptions lat;
    lat.max_latency_s = o.rpc_max_solve_ms >= 0 ? o.rpc_max_solve_ms * 1e-3 : -1.0;
    lat.spike_latency_s = o.rpc_spike_ms * 1e-3;
    lat.spike_every = o.rpc_spike_every;
    if (!o.record_io.empty() && (lat.max_latency_s >= 0 || lat.spike_every > 0 || !o.plan_tracking || o.heuristics ||
                                 !o.heuristics_file.empty() || o.adapt || o.period_adaptation))
      throw std::runtime_error("--record-io: the record's header does not carry --rpc-max-solve-ms, "
                               "--rpc-spike-ms, --no-plan-tracking, --heuristics, --heuristics-file, --adapt or "
                               "--gait-period");
    auto sched_owned = control::make_simulated_latency_scheduler(robot, rcfg, hp, fixed_latency_s, o.rpc_rate_hz,
                                                                 o.model_scale, &lat, time_model);
    const control::SimulatedLatencyRpcScheduler* sched = sched_owned.get();
    // The same safety layer as the robot's controller process and the C API (control/safety_core.h); here
    // the legs always answer and the IMU is fresh every tick, so it never holds.
    control::SafeController safe(robot, ccfg, rcfg, std::move(sched_owned), control::SafetyOptions{});
    control::FreshnessTracker freshness;
    const control::LocomotionController& ctrl = safe.controller();
    std::unique_ptr<IoRecorder> rec;
    if (!o.record_io.empty())
      rec = std::make_unique<IoRecorder>(o.record_io,
                                         IoHeader{robot_file, ctrl_file, fixed_latency_s, o.rpc_rate_hz,
                                                  o.model_scale, robot.num_legs()});

    const GaitDef* gait = find_gait(o.gait);
    if (!gait) throw std::runtime_error("--gait: unknown gait '" + o.gait + "'");
    std::vector<const GaitDef*> step_gaits;
    for (const GaitStep& g : o.gait_steps) {
      step_gaits.push_back(find_gait(g.gait));
      if (!step_gaits.back()) throw std::runtime_error("--gait-at: unknown gait '" + g.gait + "'");
    }
    std::ofstream plans;
    if (!o.plan_trace.empty()) {
      plans.open(o.plan_trace);
      if (!plans) throw std::runtime_error("--plan-trace: cannot write " + o.plan_trace);
    }

    RunMetrics metrics;
    std::vector<bool> push_done(o.pushes.size(), false);
    const double dt = sim.dt_s();
    const long n_steps = static_cast<long>(std::llround(o.duration_s / dt));
    control::JointCommands jc;
    std::array<double, 12> tau{};
    path.start(0.0);
    uint64_t last_plan = 0;
    std::array<double, 4> last_step_error;
    last_step_error.fill(std::numeric_limits<double>::quiet_NaN());
    // The adaptation metrics' pitch error counts from the first full gait cycle of locomotion on: the first
    // wrap of the overall phase after locomotion started.
    double prev_phase = -1.0;
    bool pitch_counting = false;
    const auto wall0 = std::chrono::steady_clock::now();
    for (long k = 0; k < n_steps; ++k) {
      const double t = sim.time_s();
      // Disturbances from the command line.
      for (std::size_t i = 0; i < o.pushes.size(); ++i) {
        if (push_done[i] || t < o.pushes[i].t_s) continue;
        const auto& tr = sim.truth();
        const double yaw = rpy_of(tr.quat_WB).z(), az = o.pushes[i].az_deg * M_PI / 180.0;
        const Eigen::Vector3d J = o.pushes[i].impulse_Ns * Eigen::Vector3d(std::cos(yaw + az), std::sin(yaw + az), 0.0);
        if (o.pushes[i].leg < 0)
          sim.apply_trunk_impulse(J, Eigen::Vector3d::Zero());
        else if (o.pushes[i].leg < robot.num_legs())
          sim.apply_link_impulse(o.pushes[i].leg, sim::LegLink::kShank, J,
                                 sim.link_com_L(o.pushes[i].leg, sim::LegLink::kShank));
        else
          throw std::runtime_error("--hit: the robot has no leg " + std::to_string(o.pushes[i].leg));
        metrics.mark_disturbance(t);
        push_done[i] = true;
      }
      for (const auto& d : scenario.disturbances)
        if (d.time_s >= t && d.time_s < t + dt) metrics.mark_disturbance(d.time_s);
      if (o.drop_m > 0.0 && k == 0) metrics.mark_disturbance(0.0);

      // Operator command.
      control::OperatorInput op;
      op.gait = gait;
      for (std::size_t g = 0; g < o.gait_steps.size(); ++g)
        if (t - o.start_s >= o.gait_steps[g].t_s) op.gait = step_gaits[g];
      op.body_height = o.body_height;
      const bool moving = t >= o.start_s;
      op.mode = moving ? control::Mode::kLocomotion : control::Mode::kStand;
      if (op.gait->is_static()) op.mode = control::Mode::kStand;
      const CommandStep cs = command_at(o, t - o.start_s);
      if (moving) {
        op.v_des_B = Eigen::Vector2d(cs.vx, cs.vy);
        op.yaw_rate_des = cs.yaw_rate;
      }

      // Sensors -> controller.
      const sim::Sensors& s = sim.sensors();
      const hw::JointData12& jd = path.joint_data();
      control::SensorInput in;
      in.t = t;
      in.accel_B = s.accel_B;
      in.gyro_B = s.gyro_B;
      in.quat_WB = Eigen::Quaterniond(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
      in.q = jd.q;
      in.qd = jd.qd;
      in.tau = jd.tau;
      if (k == 0) {  // before the first replies: the encoders
        in.q = s.q;
        in.qd = s.qd;
      }
      for (int i = 0; i < 4; ++i) in.leg_valid[i] = k == 0 || jd.valid[i];
      const std::array<bool, 4> leg_fresh = in.leg_valid;
      safe.step(in, freshness.update(t, /*imu_fresh=*/true, leg_fresh), op, &jc);
      if (rec) rec->write(in, op, jc);
      path.command(jc, t);
      path.actuate(s.q, s.qd, dt, &tau);
      if (sim.step(tau.data()) != sim::StepStatus::kOk) {
        res.error = "simulation stopped at t = " + std::to_string(t) + " s: " + sim.last_error();
        break;
      }

      // Metrics from truth.
      const sim::Truth& tr = sim.truth();
      const control::ControllerTelemetry& tel = ctrl.telemetry();
      TickSample ts;
      ts.t = tr.time_s;
      ts.p_W = tr.p_W;
      ts.rpy = rpy_of(tr.quat_WB);
      ts.v_W = tr.v_W;
      const Eigen::Quaterniond qt(tr.quat_WB[0], tr.quat_WB[1], tr.quat_WB[2], tr.quat_WB[3]);
      ts.yaw_rate = (qt.normalized().toRotationMatrix() * tr.omega_B).z();
      ts.v_cmd_B = tel.v_cmd_B;
      ts.yaw_rate_cmd = tel.yaw_rate_cmd;
      ts.tracking = moving && tel.mode == control::Mode::kLocomotion;
      ts.fallback = tel.fallback && (tel.mode == control::Mode::kStand || tel.mode == control::Mode::kLocomotion);
      ts.est_valid = tel.mode == control::Mode::kStand || tel.mode == control::Mode::kLocomotion;
      ts.p_est_W = ctrl.estimate().p_W;
      ts.ground_contact = ground_contact_name(tr, robot);
      ts.self_contact = tr.self_contacts > 0;
      ts.v_est_W = ctrl.estimate().v_W;
      metrics.add(ts);
      {
        const GaitScheduler& gs = ctrl.gait_scheduler();
        if (tel.mode == control::Mode::kLocomotion && !gs.gait().is_static()) {
          if (prev_phase >= 0.0 && gs.overall_phase() < prev_phase - 0.5) pitch_counting = true;
          prev_phase = gs.overall_phase();
        } else {
          prev_phase = -1.0;
        }
        if (pitch_counting) metrics.add_pitch_error(ts.rpy.y() - 0.0);  // the commanded pitch is a level body
        for (int i = 0; i < 4; ++i) {
          const control::TouchdownTelemetry& td = tel.touchdown[i];
          if (!td.touchdown) continue;
          // The footsteps are in the estimate's world frame, which drifts from the simulator's (est_pos_err_m):
          // landing and footstep are compared relative to the CoM, each in its own frame.
          const Eigen::Vector2d land = (tr.p_foot_W[i] - tr.p_W).head<2>();
          const Eigen::Vector2d p_est = ctrl.estimate().p_W.head<2>();
          const double err = (land - (td.nominal_W.head<2>() - p_est)).norm();
          metrics.add_step_error(err, (land - (td.target_W.head<2>() - p_est)).norm());
          last_step_error[i] = err;
        }
      }
      double solve_ms = 0.0;
      if (tel.plan && tel.plan->id != last_plan) {
        last_plan = tel.plan->id;
        solve_ms = tel.plan->solve_time_s * 1e3;
        metrics.add_solve(tel.plan->t_request, solve_ms);
        {  // the plan's knots 1..N against what then happens (controller time is sim time here)
          double tk = tel.plan->t_start;
          for (int k = 0; k < tel.plan->num_segments; ++k) {
            tk += tel.plan->dt[k];
            metrics.add_prediction(tk, tel.plan->x[k + 1]);
          }
        }
        if (plans.is_open()) {
          PlanContext pc;
          pc.t_request = tel.plan->t_request;
          if (moving) pc.cmd = Eigen::Vector3d(cs.vx, cs.vy, cs.yaw_rate);
          pc.cmd_ramped = Eigen::Vector3d(tel.v_cmd_B.x(), tel.v_cmd_B.y(), tel.yaw_rate_cmd);
          const GaitScheduler& gs = ctrl.gait_scheduler();
          pc.gait = gs.gait().name();
          const bool cyclic = !gs.gait().is_static() && std::isfinite(gs.period_s()) && gs.period_s() > 0.0;
          pc.period_s = cyclic ? gs.period_s() : 0.0;
          if (cyclic) {
            const double ph = gs.overall_phase() + (tel.plan->t_start - t) / gs.period_s();
            pc.phase = ph - std::floor(ph);
          }
          pc.p_W = ts.p_W;
          pc.rpy = ts.rpy;
          pc.v_W = ts.v_W;
          pc.omega_W = qt.normalized().toRotationMatrix() * tr.omega_B;
          pc.hip_B = &safe.controller().plan_executor().context().physics.hip_B;
          write_plan_line(plans, t, *tel.plan, tel.scheduled_stance, ctrl.estimate(), pc);
        }
      }
      if (on_tick) {
        TraceRow row{ts.t, ts.p_W, ts.v_W, ts.rpy, ts.yaw_rate, ts.v_cmd_B, ts.yaw_rate_cmd, {}, tel.scheduled_stance,
                     static_cast<int>(tel.mode), ts.fallback, solve_ms, ctrl.estimate().p_W, ctrl.estimate().v_W,
                     ctrl.estimate().rpy};
        for (int i = 0; i < 4; ++i) {
          row.f_cmd_W[i] = tel.leg[i].f_W;
          row.contact_true[i] = tr.contact[i];
          row.foot_W[i] = tr.p_foot_W[i];
          row.f_true_W[i] = tr.f_foot_W[i];
        }
        row.pitch_a1 = tel.adaptation.pitch_a1;
        row.pitch_a0 = tel.adaptation.pitch_a0;
        row.step_a1 = tel.adaptation.step_a1;
        row.step_a0 = tel.adaptation.step_a0;
        row.step_error = last_step_error;
        on_tick(row);
      }
      if (metrics.fell() && tr.time_s > metrics.summary().time_to_fall_s + 0.5) break;  // nothing more to learn
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    metrics.set_real_time_factor(wall > 0 ? sim.time_s() / wall : 0.0);
    res.summary = metrics.summary();
    res.summary.heuristics = hp.enabled.names();
    {
      const control::AdaptedValues& av = ctrl.telemetry().adaptation;
      if (av.pitch) res.summary.adaptation.push_back("pitch");
      if (av.stepping) res.summary.adaptation.push_back("stepping");
      res.summary.pitch_a1 = av.pitch_a1;
      res.summary.pitch_a0 = av.pitch_a0;
      for (int j = 0; j < 2; ++j) {
        res.summary.step_a1[j] = av.step_a1[j];
        res.summary.step_a0[j] = av.step_a0[j];
      }
      res.summary.adaptation_cycles = static_cast<long>(av.cycles);
    }
    res.summary.rpc_failures = static_cast<long>(safe.controller().rpc().stats().failures);
    const rpc::RpcThreadStats st = sched->solver().stats();
    // The failures by IPOPT's name (the detail); every code whose outcome is not usable, negative ones too.
    for (int i = 0; i < rpc::kNumStatusSlots; ++i) {
      const bool known = i < static_cast<int>(rpc::kIpoptStatusCodes.size());
      if (st.ipopt_status_counts[i] > 0 &&
          (!known || !rpc::solve_usable(rpc::solve_status_from_ipopt(rpc::kIpoptStatusCodes[i]))))
        res.summary.rpc_status_failures[known ? rpc::ipopt_status_name(rpc::kIpoptStatusCodes[i]) : "Other"] +=
            static_cast<long>(st.ipopt_status_counts[i]);
    }
    if (std::getenv("CHEETAH_RUN_DEBUG")) {
      std::fprintf(stderr, "solver: solves %lu successes %lu failures %lu internal %lu build %lu timeouts %lu:",
                   (unsigned long)st.solves, (unsigned long)st.successes, (unsigned long)st.failures,
                   (unsigned long)st.internal_errors, (unsigned long)st.build_errors, (unsigned long)st.timeouts);
      for (int i = 0; i < static_cast<int>(rpc::kIpoptStatusCodes.size()); ++i)
        if (st.ipopt_status_counts[i])
          std::fprintf(stderr, " [%d]=%lu", rpc::kIpoptStatusCodes[i], (unsigned long)st.ipopt_status_counts[i]);
      std::fprintf(stderr, "\n");
    }
    if (!sched->solver().last_error().empty())
      std::fprintf(stderr, "cheetah-run: last failed solve: %s\n", sched->solver().last_error().c_str());
    path.stop(sim.time_s());  // leave motor mode, as the host side does on a real stop
    if (rec && !rec->close() && res.error.empty()) res.error = "--record-io: writing " + rec->path() + " failed";
  } catch (const std::exception& e) {
    res.error = e.what();
  }
  return res;
}

}  // namespace cheetah::run
