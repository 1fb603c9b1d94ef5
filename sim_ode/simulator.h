// The ODE multibody simulator of a quadruped: trunk plus abad, thigh and shank links per leg (13 bodies for
// four legs), hinge joints with limits, viscous damping, Coulomb friction and reflected rotor inertia, a
// sphere at each foot, terrain and disturbances from a Scenario, and synthesised sensors.
//
// Use:
//   cheetah::sim::Simulator sim(model, scenario, seed, options);   // throws SimError on unusable input
//   double tau[12] = {...};                                          // joint torques, index 3*leg+joint
//   if (sim.step(tau) != StepStatus::kOk) { log(sim.last_error()); }
//   const Sensors& s = sim.sensors();  const Truth& t = sim.truth();
//
// Frames and units as everywhere in the project (docs/ARCHITECTURE.md): SI, quat_WB as (w, x, y, z), legs
// FR, FL, BR, BL, joints abad, hip, knee, q = 0 with the leg straight down.
// One Simulator is single-threaded; several may coexist in one process (each keeps its own ODE world and its
// own copy of ODE's random-number state for dWorldQuickStep).  step() does not allocate.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "model/robot_model.h"
#include "sim_ode/scenario.h"

namespace cheetah {
namespace sim {

class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class StepSolver {
  kDantzig,    // dWorldStep: exact LCP (Dantzig pivoting), the default (see docs/sim.md)
  kQuickStep,  // dWorldQuickStep: projected Gauss-Seidel with a fixed iteration count
};

enum class JointFriction {
  kRegularized,  // explicit -F tanh(qd / friction_speed_rad_s): cheap, creeps below the friction torque
  kConstraint,   // ODE hinge motor with zero speed and FMax = F: exact stiction, ~4x slower with dWorldStep
};

struct SimOptions {
  double dt_s = 0.001;                 // physics step
  StepSolver solver = StepSolver::kDantzig;
  int quickstep_iterations = 50;
  JointFriction joint_friction = JointFriction::kRegularized;
  double friction_speed_rad_s = 0.1;   // regularisation speed of the Coulomb joint friction
  bool fixed_base = false;             // trunk welded to the world at its initial pose (leg tests)
  double fixed_base_height_m = 0.6;    // trunk height above the ground when fixed_base
  bool with_legs = true;               // false: the trunk alone (physics checks)
  bool gravity = true;                 // false: zero gravity whatever the scenario says
  double max_speed_m_s = 50.0;         // any body faster than this: the state has diverged
  double max_angular_speed_rad_s = 400.0;
  bool self_collisions = true;         // legs against legs and against the trunk (false: only against terrain)
};

// What the robot's sensors report after a step (noise and bias from the scenario).
struct Sensors {
  int64_t step = 0;
  double time_s = 0.0;
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();  // specific force a - g in the IMU frame [m/s^2]
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();   // [rad/s]
  Eigen::Vector4d quat_WB{1, 0, 0, 0};                // the IMU's own orientation estimate (w, x, y, z)
  std::array<double, 12> q{};                         // joint encoders [rad]
  std::array<double, 12> qd{};                        // [rad/s]
};

// Exact state and contact information.
struct Truth {
  int64_t step = 0;
  double time_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();       // trunk CoM
  Eigen::Vector4d quat_WB{1, 0, 0, 0};
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  std::array<double, 12> q{}, qd{};
  std::array<double, 12> tau_applied{};                // torques actually applied (after the limit)
  std::array<Eigen::Vector3d, 4> p_foot_W{};           // foot sphere centres
  std::array<Eigen::Vector3d, 4> f_foot_W{};           // contact force on each foot (from joint feedback)
  std::array<bool, 4> contact{};
  double max_penetration_m = 0.0;                      // deepest foot contact this step
  // Bodies other than the feet touching the terrain this step, and robot-robot contacts (leg-leg, leg-trunk).
  bool trunk_ground_contact = false;
  std::array<bool, 4> thigh_ground_contact{}, shank_ground_contact{};
  int self_contacts = 0;                               // colliding robot geom pairs this step
  // True when a body other than a foot touches the terrain (the fall criterion's contact half).
  bool body_ground_contact() const {
    bool any = trunk_ground_contact;
    for (int l = 0; l < 4; ++l) any = any || thigh_ground_contact[l] || shank_ground_contact[l];
    return any;
  }
  Eigen::Vector3d com_W = Eigen::Vector3d::Zero();     // whole-robot centre of mass
  Eigen::Vector3d v_com_W = Eigen::Vector3d::Zero();   // its velocity
};

// The first body other than a foot that touches the terrain in `t` ("trunk", "FR thigh", "BL shank"), or ""
// when only feet do.
std::string ground_contact_name(const Truth& t, const RobotModel& model);

enum class StepStatus {
  kOk,
  kInvalidInput,  // non-finite torque: refused, nothing advanced, the simulator stays usable
  kDiverged,      // the state became non-finite or exploded: latched until reset()
};

class Simulator {
 public:
  // Builds the world.  The robot starts in its nominal stance (see stance_joint_angles) with the feet just
  // touching the terrain under it, raised by scenario.initial.drop_height_m, moving at the initial velocity.
  Simulator(const RobotModel& model, const Scenario& scenario, uint64_t seed, const SimOptions& options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // One physics step with joint torques tau[3*leg+joint] [N m], clamped at each joint's tau_max.
  StepStatus step(const double tau[12]);
  StepStatus step(const Eigen::Matrix<double, 12, 1>& tau) { return step(tau.data()); }

  // Rebuilds the initial condition (same seed: the same trajectory again); clears an error.
  void reset();
  void reset(uint64_t seed);

  // ---- poses (rigid placement of the whole robot, links follow the joint angles) ----
  // Places the robot: trunk CoM at p_W with orientation quat_WB (w, x, y, z) and joints at q; zero velocity.
  void set_configuration(const Eigen::Vector3d& p_W, const Eigen::Vector4d& quat_WB,
                         const std::array<double, 12>& q);
  // Joints only, the trunk stays where it is.
  void set_joint_configuration(const std::array<double, 12>& q);
  // Stance at a trunk height above the ground under the robot (feet touching at `height_m` + drop).
  void set_stance_pose(double height_m, double drop_height_m = 0.0);
  // Rigid-body velocity of the whole robot (every link moves with the trunk).
  void set_velocity(const Eigen::Vector3d& v_W, const Eigen::Vector3d& omega_B);

  // ---- disturbances (applied during the next step(s)); SimError on non-finite input or a full queue ----
  void apply_trunk_impulse(const Eigen::Vector3d& impulse_W, const Eigen::Vector3d& point_B);
  void apply_trunk_force(const Eigen::Vector3d& force_W, const Eigen::Vector3d& point_B, double duration_s);
  void apply_link_impulse(int leg, LegLink link, const Eigen::Vector3d& impulse_W,
                          const Eigen::Vector3d& point_L);
  // A link's centre of mass in its own frame (the point_L of a hit that turns the link least).
  Eigen::Vector3d link_com_L(int leg, LegLink link) const;

  // ---- read-out ----
  const Sensors& sensors() const { return sensors_; }
  const Truth& truth() const { return truth_; }
  int64_t step_count() const { return truth_.step; }
  double time_s() const { return truth_.time_s; }
  double dt_s() const { return options_.dt_s; }
  const RobotModel& model() const { return model_; }
  const Scenario& scenario() const { return scenario_; }
  const SimOptions& options() const { return options_; }
  // False once the state diverged (until reset()).
  bool ok() const { return !diverged_; }
  // The last refusal or divergence message (empty after a good step).
  const std::string& last_error() const { return error_; }
  double total_mass_kg() const;            // mass of all simulated bodies (rotor inertia adds no mass)
  int64_t clamped_torque_count() const { return clamped_torques_; }
  // Terrain height under (x, y) [m] (the top of whatever is there; the platform at rest).  Analytic; on a
  // rough height field the highest sample of the cell (conservative, used to place the robot).
  double terrain_height(double x, double y) const;
  // The surface ODE collides with under (x, y) [m]: a vertical ray cast on the terrain geometry as it is now
  // (the platform where it has moved to; the height field's triangles).  -inf where nothing is hit.
  double surface_height(double x, double y) const;
  // Joint angles of a stance with the trunk `height_m` above the feet' contact surface, feet under the hips.
  std::array<double, 12> stance_joint_angles(double height_m) const;

  struct World;  // ODE handles and preallocated buffers (simulator.cpp)

 private:
  void build();
  void place_initial();
  void update_readout(bool with_sensor_noise);
  bool check_finite_and_bounded();
  void apply_scheduled_disturbances();

  RobotModel model_;
  Scenario scenario_;
  SimOptions options_;
  uint64_t seed_;
  std::unique_ptr<World> w_;
  std::mt19937_64 rng_;
  Sensors sensors_;
  Truth truth_;
  Eigen::Vector3d v_prev_W_ = Eigen::Vector3d::Zero();
  std::string error_;
  bool diverged_ = false;
  int64_t clamped_torques_ = 0;
  size_t next_disturbance_ = 0;
};

}  // namespace sim
}  // namespace cheetah
