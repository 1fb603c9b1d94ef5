// A simulation scenario: terrain, contact materials, sensor noise, the initial condition and a disturbance
// schedule.  Loaded from config/scenarios/*.yaml (format in docs/sim.md); every error names the file and
// the key.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

namespace cheetah {
namespace sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Contact material.  Stiffness and damping are per contact point; they map to ODE's ERP/CFM as
// ERP = h k / (h k + c), CFM = 1 / (h k + c) (h the time step), see docs/sim.md.
struct ContactMaterial {
  double mu = 0.6;                      // Coulomb friction coefficient
  double stiffness_N_per_m = 2.0e5;     // normal contact stiffness k
  double damping_Ns_per_m = 1.0e3;      // normal contact damping c
  double restitution = 0.0;             // bounce coefficient in [0, 1]
};

enum class FrictionModel {
  kPyramid,         // |f_t,i| <= mu f_n along the slip direction and its normal (ODE Approx1)
  kInscribedCone,   // the same pyramid with mu / sqrt(2): never exceeds the Coulomb cone
};

enum class TerrainType { kFlat, kSlope, kBlocks, kStairs, kRough };

struct Box {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
  double yaw_rad = 0.0;
};

struct StairsSpec {
  double start_x_m = 0.5;      // x of the first riser
  double step_height_m = 0.05;
  double step_depth_m = 0.25;
  double width_m = 2.0;
  int num_steps = 4;
};

struct RoughSpec {
  double amplitude_m = 0.02;   // heights uniform in [0, amplitude]
  double cell_m = 0.05;        // grid spacing
  double size_m = 4.0;         // square patch side, centred at the origin
  unsigned seed = 1;
};

// A rectangle in x-y (world) whose contacts use another material.  Later patches win.
struct MaterialPatch {
  double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;
  ContactMaterial material;
};

// A kinematic box whose top face is the ground near the origin, moved as c + A sin(2 pi f t).
struct ShakingPlatform {
  bool enabled = false;
  Eigen::Vector3d size_m{1.6, 1.2, 0.1};
  double top_z_m = 0.0;                              // top face height at rest
  Eigen::Vector3d amplitude_m = Eigen::Vector3d::Zero();
  double frequency_hz = 0.0;
};

struct SensorNoise {
  Eigen::Vector3d accel_bias_B = Eigen::Vector3d::Zero();   // [m/s^2]
  double accel_noise_std = 0.0;                              // [m/s^2]
  Eigen::Vector3d gyro_bias_B = Eigen::Vector3d::Zero();    // [rad/s]
  double gyro_noise_std = 0.0;                               // [rad/s]
  double quat_noise_std_rad = 0.0;                           // orientation error (rotation vector) [rad]
  double q_noise_std_rad = 0.0;                              // joint encoder position noise
  double qd_noise_std_rad_s = 0.0;                           // joint velocity noise
};

struct InitialState {
  Eigen::Vector2d position_xy_W = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double drop_height_m = 0.0;    // the stance is placed this high above touching the ground
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
};

enum class DisturbanceType {
  kTrunkImpulse,   // impulse_W [N s] at point_B on the trunk
  kTrunkForce,     // force_W [N] at point_B, held for duration_s
  kLinkImpulse,    // impulse_W [N s] at point_L (link frame) on a leg link
};

enum class LegLink { kAbad = 0, kThigh = 1, kShank = 2 };

struct Disturbance {
  double time_s = 0.0;
  DisturbanceType type = DisturbanceType::kTrunkImpulse;
  Eigen::Vector3d vector_W = Eigen::Vector3d::Zero();   // impulse [N s] or force [N], world frame
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // point_B (trunk) or point_L (link) [m]
  double duration_s = 0.0;                              // kTrunkForce only
  int leg = 0;                                          // kLinkImpulse only
  LegLink link = LegLink::kShank;                       // kLinkImpulse only
};

struct Scenario {
  std::string name = "flat";
  std::string source = "(default)";
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};
  TerrainType terrain = TerrainType::kFlat;
  double slope_angle_rad = 0.0;           // kSlope: plane through the origin rising along +x
  std::vector<Box> blocks;                // kBlocks (and any extra boxes)
  StairsSpec stairs;                      // kStairs
  RoughSpec rough;                        // kRough
  ContactMaterial ground;
  FrictionModel friction = FrictionModel::kPyramid;
  std::vector<MaterialPatch> patches;
  ShakingPlatform platform;
  SensorNoise noise;
  InitialState initial;
  std::vector<Disturbance> disturbances;  // sorted by time
};

// Loads a scenario file; throws ScenarioError("<file>: key 'a.b': expected ...").
Scenario load_scenario(const std::string& path);
// Same from YAML text; `origin` names the source in messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& origin);
// Leg name (FR, FL, BR, BL) -> index, or -1.
int leg_index_from_name(const std::string& name);

}  // namespace sim
}  // namespace cheetah
