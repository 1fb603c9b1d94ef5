// cheetah-run: one closed-loop experiment in one process (controller + ODE simulator + leg boards), faster
// than real time, printing the metrics (one JSON object with --json).
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "apps/common/cli_args.h"
#include "apps/run/experiment.h"

int main(int argc, char** argv) {
  using namespace cheetah::run;
  if (cheetah::apps::help_requested(argc, argv)) {
    std::fputs(run_usage().c_str(), stdout);
    return 0;
  }
  RunOptions opt;
  try {
    opt = parse_run_options(argc, argv);
  } catch (const cheetah::apps::CliError& e) {
    return cheetah::apps::usage_error("cheetah-run", e.what(), run_usage());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cheetah-run: %s\n", e.what());
    return 2;
  }
  std::ofstream trace;
  if (!opt.trace.empty()) {
    trace.open(opt.trace);
    if (!trace) {
      std::fprintf(stderr, "cheetah-run: cannot write %s\n", opt.trace.c_str());
      return 2;
    }
    trace << "t,x,y,z,vx,vy,vz,roll,pitch,yaw,yaw_rate,vx_cmd,vy_cmd,yaw_rate_cmd,mode,fallback,solve_ms";
    for (int i = 0; i < 4; ++i) trace << ",fx" << i << ",fy" << i << ",fz" << i << ",stance" << i;
    trace << ",x_est,y_est,z_est,vx_est,vy_est,vz_est,roll_est,pitch_est,yaw_est";
    for (int i = 0; i < 4; ++i)
      trace << ",contact" << i << ",foot_z" << i << ",fz_true" << i << ",foot_x" << i << ",foot_y" << i << ",fx_true"
            << i << ",fy_true" << i;
    trace << ",pitch_a1,pitch_a0,step_a1_x,step_a1_y,step_a0_x,step_a0_y";
    for (int i = 0; i < 4; ++i) trace << ",step_err" << i;
    trace << "\n";
  }
  long n = 0;
  const ExperimentResult r = run_experiment(opt, [&](const TraceRow& row) {
    if (!trace.is_open() || (n++ % 5 != 0 && row.solve_ms <= 0.0)) return;
    trace << row.t << "," << row.p_W.x() << "," << row.p_W.y() << "," << row.p_W.z() << "," << row.v_W.x() << ","
          << row.v_W.y() << "," << row.v_W.z() << "," << row.rpy.x() << "," << row.rpy.y() << "," << row.rpy.z()
          << "," << row.yaw_rate << "," << row.v_cmd.x() << "," << row.v_cmd.y() << "," << row.yaw_rate_cmd << ","
          << row.mode << "," << row.fallback << "," << row.solve_ms;
    for (int i = 0; i < 4; ++i)
      trace << "," << row.f_cmd_W[i].x() << "," << row.f_cmd_W[i].y() << "," << row.f_cmd_W[i].z() << ","
            << row.stance[i];
    for (const Eigen::Vector3d* v : {&row.p_est_W, &row.v_est_W, &row.rpy_est})
      trace << "," << v->x() << "," << v->y() << "," << v->z();
    for (int i = 0; i < 4; ++i)
      trace << "," << row.contact_true[i] << "," << row.foot_W[i].z() << "," << row.f_true_W[i].z() << ","
            << row.foot_W[i].x() << "," << row.foot_W[i].y() << "," << row.f_true_W[i].x() << ","
            << row.f_true_W[i].y();
    trace << "," << row.pitch_a1 << "," << row.pitch_a0 << "," << row.step_a1.x() << "," << row.step_a1.y() << ","
          << row.step_a0.x() << "," << row.step_a0.y();
    for (int i = 0; i < 4; ++i) trace << "," << row.step_error[i];
    trace << "\n";
  });
  if (!r.error.empty()) {
    std::fprintf(stderr, "cheetah-run: %s\n", r.error.c_str());
    // The metrics up to the error, marked: a reader of the JSON alone must not take them for a run.  An error
    // before the first simulated step (a bad file or flag) has no metrics at all: zeros would read as
    // "did not fall, recovered".
    if (opt.json) {
      const std::string msg =
          nlohmann::json(r.error).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      std::string j = r.summary.duration_s > 0.0 ? RunMetrics::to_json(r.summary) : std::string("{}");
      j.insert(1, "\"error\": " + msg + (j.size() > 2 ? ", " : ""));
      std::printf("%s\n", j.c_str());
    }
    return 1;
  }
  if (opt.json) {
    std::printf("%s\n", RunMetrics::to_json(r.summary).c_str());
  } else {
    const auto& s = r.summary;
    std::printf("%s: %.1f s, vx_rmse %.3f m/s, vy_rmse %.3f m/s, yaw_rate_rmse %.3f rad/s, max roll %.1f deg, "
                "max pitch %.1f deg, rpc %.0f Hz (solve median %.1f ms, p99 %.1f ms), fallback %.0f%%, "
                "real-time factor %.2f\n",
                s.fell ? "FELL" : "ok", s.duration_s, s.vx_rmse, s.vy_rmse, s.yaw_rate_rmse, s.max_abs_roll_deg,
                s.max_abs_pitch_deg, s.rpc_rate_hz_median, s.solve_ms_median, s.solve_ms_p99,
                100 * s.fallback_fraction, s.real_time_factor);
  }
  return r.summary.fell ? 3 : 0;
}
