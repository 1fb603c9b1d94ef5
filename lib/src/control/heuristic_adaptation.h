// Model-parameter adaptation of the linear heuristics (thesis 4.4, eqs. 4.33-4.34): the parameters of
// H(v_j) = a1 v_j + a0 learned on line from the error between the operator's desired state and the actual one,
// summed over whole gait cycles.  Pure logic: no I/O, no allocation after construction.
//
// The law, per linear heuristic (LinearHeuristicLaw):
//   during a cycle, samples e = desired - actual and v_j;       S = the cycle's mean of e, v = the mean of v_j
//   at the cycle's end (4.34):  |v| <  v_min:  a0 += clamp(k0 S,     +-max_step_a0)
//                               |v| >= v_min:  a1 += clamp(k1 S / v, +-max_step_a1)
//   then |a0 - a0_file| <= range_a0 and |a1 - a1_file| <= range_a1 (no wind-up).
// Sign: e is desired minus actual, and the heuristic's output moves the actual value the same way as the
// heuristic (a reference the loop tracks), so an error of one sign pushes the parameter that way cycle after
// cycle until the offset is gone: an integral term on the cycle-mean error.  The thesis writes the step as
// -grad R with R = -|sum e| (4.33); its magnitude grows with the error ("large errors take larger steps"),
// which is what k S is; the 1 / v of the a1 step makes k1 S the change of H at the cycle's speed, so both
// branches change the heuristic's output by the same k S.  The sum over a cycle is normalised to its mean so
// that the gains do not depend on the period or the control rate.
//
// Applied (HeuristicAdaptation) to
//  - pitch: the orientation compensation's pitch a1[1], a0[1] (4.12), v_j the commanded forward velocity; e is
//    the operator's level body (0) minus the estimated pitch, every tick;
//  - stepping: translational stepping a1, a0 per axis x, y (4.23), v_j the commanded velocity along the axis;
//    e is, at each scheduled touchdown, the footstep the controller calculated without the learned shift minus
//    where the foot actually is (heading frame), so the feet come to land where the unadapted heuristic and
//    plan put them (thesis Fig. 4-15: the swing leg's tracking error is absorbed by the commanded footstep).
// Cycle boundaries: the gait scheduler's overall phase wrapping 1 -> 0.  The samples before the first wrap
// after locomotion starts (or after a gait change, or a stop) are dropped: only full cycles update.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Dense>

#include "heuristics/heuristic_params.h"

namespace cheetah::control {

// One law's gains and limits (controller file `adaptation.pitch`, `adaptation.stepping`).  The initializers
// are the Mini Cheetah's pitch block.
struct LinearLawParams {
  double k0 = 0.5;             // a0 step per unit of the cycle's mean error [-]
  double k1 = 0.5;             // a1 step per unit of mean error over |v_j| [-]
  double v_min = 0.3;          // |v_j| below this: a0 adapts, else a1 [m/s]
  double max_step_a0 = 0.02;   // largest change of a0 in one cycle (units of a0)
  double max_step_a1 = 0.02;   // largest change of a1 in one cycle (units of a1)
  double range_a0 = 0.2;       // a0 stays within this of the heuristics file's value
  double range_a1 = 0.2;       // a1 likewise
};

// Which laws run, and their parameters (controller file `adaptation:`; the initializers equal the shipped
// config/controller/mini_cheetah.yaml: both off).
struct AdaptationConfig {
  bool pitch = false;
  bool stepping = false;
  LinearLawParams pitch_law;
  LinearLawParams stepping_law{0.5, 0.5, 0.3, 0.01, 0.01, 0.1, 0.1};
  bool any() const { return pitch || stepping; }
  // "pitch", "stepping" of the laws on, in that order.
  std::string names() const;
};

// The one parser of a law list given outside the file (cheetah-run --adapt): "none" or NAME[,NAME...] of
// pitch, stepping.  Sets cfg->pitch and cfg->stepping.  Throws std::invalid_argument naming the bad item and
// the valid names; an empty item or a name given twice is refused too.
void parse_adaptation_list(const std::string& spec, AdaptationConfig* cfg);

// (4.33)-(4.34) for one linear heuristic H(v) = a1 v + a0.
class LinearHeuristicLaw {
 public:
  enum class Update : int8_t { kNone = 0, kA0 = 1, kA1 = 2 };

  LinearHeuristicLaw() = default;
  // a1, a0: the heuristics file's values, the centre of the bounds.
  LinearHeuristicLaw(const LinearLawParams& params, double a1, double a0);

  // One sample of the error (desired - actual) and of the independent variable v_j.  Non-finite samples are
  // ignored.
  void add(double error, double v);
  // The cycle ended: applies (4.34) to the samples since the last end_cycle() / drop_cycle() and starts the
  // next cycle.  Without samples nothing changes.
  Update end_cycle();
  // Forgets the samples of the cycle in progress (a partial cycle).
  void drop_cycle();

  double a1() const { return a1_; }
  double a0() const { return a0_; }
  int samples() const { return n_; }
  // The last completed cycle's mean error S and mean v_j.
  double last_error() const { return last_error_; }
  double last_v() const { return last_v_; }

 private:
  LinearLawParams p_;
  double a1_file_ = 0.0, a0_file_ = 0.0, a1_ = 0.0, a0_ = 0.0;
  double sum_e_ = 0.0, sum_v_ = 0.0;
  int n_ = 0;
  double last_error_ = 0.0, last_v_ = 0.0;
};

// The values the laws have learned, as the RPC command carries them (rpc::LearnedHeuristics) and the
// telemetry shows them.
struct AdaptedValues {
  bool pitch = false, stepping = false;             // which laws run (their values replace the file's)
  double pitch_a1 = 0.0, pitch_a0 = 0.0;            // orientation compensation pitch [rad s/m], [rad]
  Eigen::Vector2d step_a1 = Eigen::Vector2d::Zero(); // translational stepping x, y [s]
  Eigen::Vector2d step_a0 = Eigen::Vector2d::Zero(); // [m]
  uint64_t cycles = 0;                              // full gait cycles the laws have seen
};

// One tick's input to the adaptation stage.
struct AdaptationInput {
  bool cycling = false;             // locomotion in a stepping gait: cycles count
  int gait_id = 0;                  // a change drops the cycle in progress
  double overall_phase = 0.0;       // the scheduler's Phi_0 in [0, 1)
  double pitch_est = 0.0;           // estimated pitch [rad]
  double yaw_est = 0.0;             // estimated yaw [rad] (the heading frame of the step errors)
  Eigen::Vector2d v_cmd_H = Eigen::Vector2d::Zero();  // the ramped command, heading frame [m/s]
  double step_scale = 1.0;          // rpc::RpcCommand::step_scale in force
  int num_legs = 0;
  const uint8_t* scheduled = nullptr;             // [leg] the gait schedule's stance this tick
  const Eigen::Vector3d* footstep_W = nullptr;    // [leg] this tick's swing target (LegTarget::footstep_W)
  // [leg] the feet from the leg kinematics about the estimated body (the Kalman filter's foot states lag a
  // swinging foot by centimetres at touchdown).
  const Eigen::Vector3d* p_foot_W = nullptr;
};

// Per leg, a touchdown seen this tick (the schedule's swing -> stance).
struct TouchdownTelemetry {
  bool touchdown = false;
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();   // the footstep the swing leg was sent to
  Eigen::Vector3d nominal_W = Eigen::Vector3d::Zero();  // that footstep without the learned shift
};

class HeuristicAdaptation {
 public:
  static constexpr int kMaxLegs = 8;

  HeuristicAdaptation() = default;
  // The learned values start at (and are bounded around) the heuristics file's.
  HeuristicAdaptation(const AdaptationConfig& cfg, const HeuristicParams& heuristics);

  // Once per control tick, after the plan stage (this tick's footstep targets).
  void update(const AdaptationInput& in);

  const AdaptedValues& values() const { return values_; }
  const TouchdownTelemetry& touchdown(int leg) const { return td_[leg]; }
  const LinearHeuristicLaw& pitch_law() const { return pitch_; }
  const LinearHeuristicLaw& step_law(int axis) const { return step_[axis]; }

 private:
  void drop_cycle();
  void end_cycle();
  void publish();

  AdaptationConfig cfg_;
  LinearHeuristicLaw pitch_;
  std::array<LinearHeuristicLaw, 2> step_;
  Eigen::Vector2d step_a1_file_ = Eigen::Vector2d::Zero(), step_a0_file_ = Eigen::Vector2d::Zero();
  AdaptedValues values_;
  bool armed_ = false;  // a wrap was seen since cycling began: the samples belong to a full cycle
  bool was_cycling_ = false;
  int gait_id_ = -1;
  double prev_phase_ = 0.0;
  std::array<uint8_t, kMaxLegs> prev_scheduled_{};
  std::array<Eigen::Vector3d, kMaxLegs> swing_target_W_{};
  std::array<bool, kMaxLegs> has_target_{};
  std::array<TouchdownTelemetry, kMaxLegs> td_{};
};

}  // namespace cheetah::control
