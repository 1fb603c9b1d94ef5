// Parameters of the extracted locomotion heuristics (thesis Table C.2, chapter 4), loaded from
// config/heuristics/<robot>.yaml.  Immutable after load.
//
// Frames: every velocity an extracted heuristic depends on is expressed in the heading frame H (the world
// frame rotated by the yaw angle), and every footstep offset it returns is in H too; the caller rotates the
// offset into the world frame with R_z(psi).  This matches the thesis' use of body-relative footsteps and
// makes the parameters independent of the robot's heading.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace cheetah {

// The heuristics that can be switched off, in the parameter file's order: the footstep heuristics of thesis
// Table 4.1 (translational stepping 4.23, in-place turning 4.26, high-speed turning 4.30), the capture point
// (Table C.1: an analytic heuristic of its own, on the velocity ERROR pdot - pdot_des, where translational
// stepping is the extracted fit on the velocity itself), and the body-state heuristics of Table 4.1
// (orientation compensation 4.11-4.12, periodic orientation 4.13, height compensation).  With none of them
// the references are the thesis' base case (4.20): feet under the hips, level body at the commanded height.
// Hip-centred stepping (4.20) and the force heuristics (impulse scaling, centripetal force, Table C.1) are
// not switchable: they are that base case.
enum class Heuristic : int {
  kTranslationalStepping,
  kInPlaceTurning,
  kHighSpeedTurning,
  kCapturePoint,
  kOrientationCompensation,
  kPeriodicOrientation,
  kHeightCompensation,
  kCount
};
constexpr int kNumHeuristics = static_cast<int>(Heuristic::kCount);

// "translational_stepping", ... (the parameter file's block names).
const char* heuristic_name(Heuristic h);

// Which heuristics contribute to the references.  Default: all.
class HeuristicSet {
 public:
  HeuristicSet() = default;  // all
  static HeuristicSet all() { return HeuristicSet((1u << kNumHeuristics) - 1u); }
  static HeuristicSet none() { return HeuristicSet(0u); }
  bool has(Heuristic h) const { return (bits_ >> static_cast<int>(h)) & 1u; }
  HeuristicSet with(Heuristic h, bool on) const {
    const unsigned b = 1u << static_cast<int>(h);
    return HeuristicSet(on ? bits_ | b : bits_ & ~b);
  }
  bool operator==(const HeuristicSet& o) const { return bits_ == o.bits_; }
  bool operator!=(const HeuristicSet& o) const { return bits_ != o.bits_; }
  // The names of the heuristics on, in Heuristic order.
  std::vector<std::string> names() const;

 private:
  explicit HeuristicSet(unsigned bits) : bits_(bits) {}
  unsigned bits_ = (1u << kNumHeuristics) - 1u;
};

// The one parser of a heuristic list given outside the file (cheetah-run --heuristics, the C API's and the
// Python package's `heuristics` option): "all", "none", or NAME[,NAME...].  Throws std::invalid_argument
// naming the bad item and the valid names ("unknown heuristic 'x' (valid: none, all, translational_stepping,
// ...)"); an empty item or a name given twice is refused too.
HeuristicSet parse_heuristic_set(const std::string& spec);

struct HeuristicParams {
  std::string robot;
  // The file's optional `enabled: [NAME, ...]` list ([] = none; absent = all).  The parameters of a heuristic
  // that is off are still required and read.
  HeuristicSet enabled = HeuristicSet::all();
  // Translational stepping (4.21-4.23): r += a1 .* pdot_H + a0 [s], [m].  Raibert's choice a1 = T_stance / 2
  // puts the foot under the hip at mid-stance.
  Eigen::Vector3d step_trans_a1 = Eigen::Vector3d(0.125, 0.125, 0.0);
  Eigen::Vector3d step_trans_a0 = Eigen::Vector3d::Zero();
  // In-place turning (4.24-4.26): r_i += a1_i * yawdot + a0 with a1_i = turn_gain * (z x r_hip,i) (the tangent
  // of the hip's circle about the CoM) [s].
  double step_turn_gain = 0.125;
  Eigen::Vector3d step_turn_a0 = Eigen::Vector3d::Zero();
  // High-speed turning (4.27-4.30): r += a1 .* (pdot x Thetadot) + a0, with the approximation (4.27);
  // the analysis (4.31) gives a1 = p_z / |g| [s^2].
  Eigen::Vector3d step_highspeed_a1 = Eigen::Vector3d(0.03, 0.03, 0.0);
  Eigen::Vector3d step_highspeed_a0 = Eigen::Vector3d::Zero();
  // Capture point gain multiplying sqrt(p_z / |g|) (Table C.1; 1 = the thesis' form).
  double capture_point_gain = 1.0;
  // Orientation compensation (4.11-4.12): roll = a1[0] * pdot_y,H + a0[0]; pitch = a1[1] * pdot_x,H + a0[1].
  Eigen::Vector2d orient_a1 = Eigen::Vector2d::Zero();
  Eigen::Vector2d orient_a0 = Eigen::Vector2d::Zero();
  // Periodic orientation (4.13): (roll, pitch) += b .* sin(c .* Phi + d), Phi the overall gait phase.
  Eigen::Vector2d periodic_b = Eigen::Vector2d::Zero();
  Eigen::Vector2d periodic_c = Eigen::Vector2d::Constant(12.566);
  Eigen::Vector2d periodic_d = Eigen::Vector2d::Zero();
  // Height compensation (Table 4.1): z offset added to the commanded height, a2 v^2 + a1 v + a0, v = pdot_x,H.
  double height_a2 = 0.0, height_a1 = 0.0, height_a0 = 0.0;
};

// Loads a heuristics file.  Throws ModelError naming the file and the key on any missing or bad value.
HeuristicParams load_heuristic_params(const std::string& path);
HeuristicParams parse_heuristic_params(const std::string& yaml_text, const std::string& origin);

}  // namespace cheetah
