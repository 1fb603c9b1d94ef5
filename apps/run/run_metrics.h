// Locomotion metrics of one closed-loop run, computed from simulator truth (never from the controller's
// own estimate).  Fed once per control tick; summarised at the end as the JSON of `cheetah-run --json`.
#pragma once

#include <map>
#include <string>

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace cheetah::run {

// The one fall criterion (docs/results.md): a body other than a foot touches the ground, or |roll| or |pitch|
// passes fall_tilt_deg (or the state is no longer finite).
struct MetricsConfig {
  double fall_tilt_deg = 45.0;
  double settle_window_s = 1.0;        // recovered once errors stay small for this long
  double recover_vel_err = 0.25;       // [m/s] |v_xy - v_cmd| bound while settled
  double recover_tilt_deg = 10.0;      // tilt bound while settled
  double skip_initial_s = 0.5;         // tracking errors ignore the first moments (stand-up)
};

struct TickSample {
  double t = 0.0;                                  // sim time [s]
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   // truth CoM position
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();   // truth roll, pitch, yaw [rad]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();   // truth CoM velocity, world
  double yaw_rate = 0.0;                           // truth yaw rate [rad/s]
  Eigen::Vector2d v_cmd_B = Eigen::Vector2d::Zero();  // commanded (ramped) body velocity
  double yaw_rate_cmd = 0.0;
  bool tracking = true;                            // false while standing up / commanded to stand
  bool fallback = false;                           // this tick ran on heuristics, not an RPC solution
  bool est_valid = false;
  std::string ground_contact;                      // a body other than a foot touching the ground ("" none)
  bool self_contact = false;                       // legs touching each other or the trunk
  Eigen::Vector3d p_est_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_est_W = Eigen::Vector3d::Zero();
};

class RunMetrics {
 public:
  explicit RunMetrics(const MetricsConfig& cfg = {});
  void add(const TickSample& s);
  void mark_disturbance(double t);           // a push / drop / leg hit happened at time t
  void add_solve(double t_request, double solve_ms);
  void set_real_time_factor(double rtf) { rtf_ = rtf; }
  // The truth pitch minus the commanded level body (0) [rad], one sample per tick from the first full gait
  // cycle of locomotion on (the caller decides); samples after a fall are not counted.
  void add_pitch_error(double e_rad);
  // One touchdown: |landing - footstep| horizontally, against the footstep calculated without the learned
  // shift (nominal) and against the one the swing leg was sent to (target) [m].
  void add_step_error(double nominal_m, double target_m);
  // A state the plan predicts for sim time t_due: [p, Theta, pdot, Thetadot] (the RPC's x).  Compared with the
  // truth of the first tick at or after t_due (gain tuning's predicted-state error, thesis 5.4), while
  // tracking and before a fall.
  void add_prediction(double t_due, const Eigen::Matrix<double, 12, 1>& x_pred);
  bool fell() const { return fell_; }

  struct Summary {
    bool fell = false;
    double time_to_fall_s = -1.0;
    std::string fall_cause;     // "" or what made it a fall: "tilt 47.2 deg", "trunk touched the ground", ...
    double vx_rmse = 0, vy_rmse = 0, yaw_rate_rmse = 0;
    double max_abs_roll_deg = 0, max_abs_pitch_deg = 0, mean_abs_roll_deg = 0, mean_abs_pitch_deg = 0;
    bool recovered = true;
    double recovery_time_s = 0.0;
    long rpc_solves = 0;
    long rpc_failures = 0;      // solves that did not reach IPOPT success (their plans were not used)
    std::map<std::string, long> rpc_status_failures;  // those failures by IPOPT status name
    double rpc_rate_hz_median = 0, solve_ms_median = 0, solve_ms_p99 = 0;
    double fallback_fraction = 0;
    double est_pos_err_m = 0, est_vel_rmse = 0;
    double real_time_factor = 0;
    double distance_m = 0;
    double self_contact_s = 0;  // time with legs touching each other or the trunk (before a fall)
    double first_self_contact_s = -1;
    double duration_s = 0;
    // Not a metric: the locomotion heuristics the run's references used (HeuristicSet::names()).
    std::vector<std::string> heuristics;
    // Model-parameter adaptation (thesis 4.33-4.34): the laws on, the values at the end (the file's for a law
    // that is off), the gait cycles seen; the errors the laws act on, from truth, adapting or not.
    std::vector<std::string> adaptation;
    double pitch_a1 = 0, pitch_a0 = 0;
    double step_a1[2] = {0, 0}, step_a0[2] = {0, 0};
    long adaptation_cycles = 0;
    double pitch_error_mean_rad = 0, pitch_error_std_rad = 0;
    long pitch_error_samples = 0;
    double step_error_mean_m = 0, step_target_error_mean_m = 0;
    long touchdowns = 0;
    // How well the plans predict what the robot then does (add_prediction), RMS over every knot of every plan:
    // CoM velocity (norm of the 3-vector), roll and pitch (norm), yaw rate, CoM height.
    double prediction_vel_rmse = 0, prediction_tilt_rmse_rad = 0, prediction_yaw_rate_rmse = 0,
           prediction_height_rmse_m = 0;
    long prediction_samples = 0;
  };
  Summary summary() const;
  static std::string to_json(const Summary& s);

 private:
  MetricsConfig cfg_;
  std::vector<TickSample> ticks_;
  std::vector<double> disturbances_;
  std::vector<double> solve_t_, solve_ms_;
  double pitch_sum_ = 0, pitch_sq_ = 0, step_sum_ = 0, step_target_sum_ = 0;
  long pitch_n_ = 0, step_n_ = 0;
  std::multimap<double, Eigen::Matrix<double, 12, 1>> pending_;  // predictions by due time
  double pred_sq_[4] = {0, 0, 0, 0};
  long pred_n_ = 0;
  bool fell_ = false;
  double t_fall_ = -1.0;
  std::string fall_cause_;
  double rtf_ = 0.0;
};

}  // namespace cheetah::run
