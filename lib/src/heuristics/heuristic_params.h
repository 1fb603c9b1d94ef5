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

namespace cheetah {

struct HeuristicParams {
  std::string robot;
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
