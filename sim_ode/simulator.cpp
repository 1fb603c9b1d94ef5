// ODE multibody robot, terrain, contacts, disturbances and sensor synthesis.
//
// Modelling choices (details and numbers in docs/sim.md):
//  - Reflected rotor inertia N^2 I_rotor is added to the child link's inertia about the joint axis.
//  - Coulomb joint friction is an explicit regularised torque -F tanh(qd / w_s) by default (an ODE hinge motor
//    with zero target speed and FMax = F, exact stiction, is the option kConstraint: it makes dWorldStep ~4x
//    slower); viscous damping is an explicit torque -b qd.
//  - Contacts: ODE soft constraints with ERP/CFM from a per-material stiffness and damping; friction pyramid
//    (Approx1) whose first direction is aligned with the slip velocity.
//  - The trunk box, a capsule around each thigh and shank and the foot spheres collide with the terrain; the
//    legs also collide with each other and the shanks and feet with the trunk (self-collisions; a leg's own
//    links, and a thigh and the trunk it hangs from, do not).  Truth reports which bodies touch the ground.
#include "sim_ode/simulator.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace cheetah {
namespace sim {
namespace {

constexpr unsigned long kRobotCategory = 1;
constexpr unsigned long kTerrainCategory = 2;
constexpr int kMaxContactsPerPair = 8;
constexpr int kMaxFootContacts = 64;
constexpr int kMaxPendingForces = 32;

// What a robot geom is (dGeomSetData points at one of these, owned by the World).
enum class Part { kTrunk, kThigh, kShank, kFoot };
struct GeomTag {
  Part part = Part::kTrunk;
  int leg = -1;
};
// Robot-robot contacts: hard aluminium-and-plastic against each other (docs/sim.md).
constexpr double kSelfMu = 0.3;
constexpr double kSelfStiffness_N_per_m = 5e4;
constexpr double kSelfDamping_Ns_per_m = 500.0;

Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

void to_ode(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0.0;
  }
}
Eigen::Matrix3d from_ode(const dReal* R) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R[4 * r + c];
  return m;
}
Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }

// A rigid transform (rotation, origin) of a link frame in the world.
struct Frame {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  Frame child(const Eigen::Matrix3d& Rrel, const Eigen::Vector3d& orel) const { return {R * Rrel, o + R * orel}; }
};

// Contact stiffness and damping as ODE's ERP and CFM at step h.
void soft_params(const ContactMaterial& m, double h, double* erp, double* cfm) {
  const double denom = h * m.stiffness_N_per_m + m.damping_Ns_per_m;
  *erp = h * m.stiffness_N_per_m / denom;
  *cfm = 1.0 / denom;
}

}  // namespace

struct Simulator::World {
  struct PendingForce {
    dBodyID body = nullptr;
    Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d rel_pos = Eigen::Vector3d::Zero();  // relative to the body's CoM, body frame
    int64_t steps_left = 0;
  };

  dWorldID world = nullptr;
  dSpaceID robot_space = nullptr, terrain_space = nullptr;
  dJointGroupID contact_group = nullptr;
  dBodyID trunk = nullptr;
  std::array<std::array<dBodyID, 3>, 4> links{};
  std::array<dJointID, 12> hinges{};
  dJointID base_weld = nullptr;
  dGeomID trunk_geom = nullptr;
  std::array<dGeomID, 4> feet{};
  std::vector<GeomTag> tags;  // reserved once: geoms point into it
  std::vector<dGeomID> terrain_geoms;
  dHeightfieldDataID heightfield = nullptr;
  std::vector<double> heights;
  int hf_samples = 0;
  dBodyID platform = nullptr;
  dGeomID ray = nullptr;  // surface_height() probe, in no space
  Eigen::Vector3d platform_rest_W = Eigen::Vector3d::Zero();
  // Per-step contact bookkeeping (preallocated).
  std::array<dJointFeedback, kMaxFootContacts> feedback{};
  std::array<int, kMaxFootContacts> feedback_foot{};
  int num_feedback = 0;
  std::array<bool, 4> foot_contact{};
  bool trunk_contact = false;
  std::array<bool, 4> thigh_contact{}, shank_contact{};
  int self_contacts = 0;
  double max_depth = 0.0;
  std::array<PendingForce, kMaxPendingForces> forces{};
  int num_forces = 0;
  unsigned long ode_rand_state = 0;
  // For the collision callback.
  const Scenario* scenario = nullptr;
  double dt = 0.001;
  int num_legs = 0;
};

namespace {

const ContactMaterial& material_at(const Scenario& s, double x, double y) {
  for (auto it = s.patches.rbegin(); it != s.patches.rend(); ++it)
    if (x >= it->x_min_m && x <= it->x_max_m && y >= it->y_min_m && y <= it->y_max_m) return it->material;
  return s.ground;
}

void near_callback(void* data, dGeomID a, dGeomID b) {
  if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
    dSpaceCollide2(a, b, data, &near_callback);
    return;
  }
  auto* w = static_cast<Simulator::World*>(data);
  // Robot geom first, so that body1 of each contact joint is the robot's.
  if (dGeomGetCategoryBits(a) != kRobotCategory) std::swap(a, b);
  if (dGeomGetCategoryBits(a) != kRobotCategory || dGeomGetCategoryBits(b) != kTerrainCategory) return;
  dContactGeom cg[kMaxContactsPerPair];
  const int n = dCollide(a, b, kMaxContactsPerPair, cg, sizeof(dContactGeom));
  if (n <= 0) return;
  const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  const auto* tag = static_cast<const GeomTag*>(dGeomGetData(a));
  const int foot = tag && tag->part == Part::kFoot ? tag->leg : -1;
  if (tag && tag->part == Part::kTrunk) w->trunk_contact = true;
  if (tag && tag->part == Part::kThigh) w->thigh_contact[tag->leg] = true;
  if (tag && tag->part == Part::kShank) w->shank_contact[tag->leg] = true;
  const Scenario& s = *w->scenario;
  for (int i = 0; i < n; ++i) {
    dContact c;
    c.geom = cg[i];
    const ContactMaterial& m = material_at(s, cg[i].pos[0], cg[i].pos[1]);
    double erp = 0, cfm = 0;
    soft_params(m, w->dt, &erp, &cfm);
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactFDir1;
    c.surface.mu = s.friction == FrictionModel::kInscribedCone ? m.mu / std::sqrt(2.0) : m.mu;
    c.surface.soft_erp = erp;
    c.surface.soft_cfm = cfm;
    if (m.restitution > 0.0) {
      c.surface.mode |= dContactBounce;
      c.surface.bounce = m.restitution;
      c.surface.bounce_vel = 0.05;
    }
    // First friction direction along the slip velocity (or world x projected on the tangent plane), so the
    // pyramid limits the friction force along the slip to exactly mu f_n.
    const Eigen::Vector3d nrm(cg[i].normal[0], cg[i].normal[1], cg[i].normal[2]);
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    dVector3 pv;
    if (ba) {
      dBodyGetPointVel(ba, cg[i].pos[0], cg[i].pos[1], cg[i].pos[2], pv);
      v += vec(pv);
    }
    if (bb) {
      dBodyGetPointVel(bb, cg[i].pos[0], cg[i].pos[1], cg[i].pos[2], pv);
      v -= vec(pv);
    }
    Eigen::Vector3d t = v - v.dot(nrm) * nrm;
    if (t.norm() < 1e-6) {
      t = Eigen::Vector3d::UnitX() - nrm.x() * nrm;
      if (t.norm() < 1e-3) t = Eigen::Vector3d::UnitY() - nrm.y() * nrm;
    }
    t.normalize();
    c.fdir1[0] = t.x();
    c.fdir1[1] = t.y();
    c.fdir1[2] = t.z();
    c.fdir1[3] = 0.0;
    const dJointID j = dJointCreateContact(w->world, w->contact_group, &c);
    dJointAttach(j, ba, bb);
    if (foot >= 0) {
      w->foot_contact[foot] = true;
      w->max_depth = std::max(w->max_depth, static_cast<double>(cg[i].depth));
      if (w->num_feedback < kMaxFootContacts) {
        dJointSetFeedback(j, &w->feedback[w->num_feedback]);
        w->feedback_foot[w->num_feedback] = foot;
        ++w->num_feedback;
      }
    }
  }
}

// Robot against robot: which pairs collide.  Not a leg's own links (they meet at their joints), nor a thigh
// and the trunk (it hangs from the trunk's side at the hip); the trunk and other legs' links and feet do.
bool self_pair_collides(const GeomTag& a, const GeomTag& b) {
  if (a.part == Part::kTrunk || b.part == Part::kTrunk) {
    const GeomTag& leg = a.part == Part::kTrunk ? b : a;
    return leg.part == Part::kShank || leg.part == Part::kFoot;
  }
  return a.leg != b.leg;
}

void self_callback(void* data, dGeomID a, dGeomID b) {
  auto* w = static_cast<Simulator::World*>(data);
  const auto* ta = static_cast<const GeomTag*>(dGeomGetData(a));
  const auto* tb = static_cast<const GeomTag*>(dGeomGetData(b));
  if (!ta || !tb || !self_pair_collides(*ta, *tb)) return;
  dContactGeom cg[kMaxContactsPerPair];
  const int n = dCollide(a, b, kMaxContactsPerPair, cg, sizeof(dContactGeom));
  if (n <= 0) return;
  const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  ContactMaterial m;
  m.stiffness_N_per_m = kSelfStiffness_N_per_m;
  m.damping_Ns_per_m = kSelfDamping_Ns_per_m;
  double erp = 0, cfm = 0;
  soft_params(m, w->dt, &erp, &cfm);
  for (int i = 0; i < n; ++i) {
    dContact c;
    c.geom = cg[i];
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = kSelfMu;
    c.surface.soft_erp = erp;
    c.surface.soft_cfm = cfm;
    const dJointID j = dJointCreateContact(w->world, w->contact_group, &c);
    dJointAttach(j, ba, bb);
  }
  ++w->self_contacts;
}

void set_body_mass(dBodyID body, const LinkInertia& li, const Eigen::Vector3d& extra_diag) {
  dMass m;
  const Eigen::Matrix3d I = li.inertia + extra_diag.asDiagonal().toDenseMatrix();
  dMassSetParameters(&m, li.mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  dBodySetMass(body, &m);
}

void set_body_pose(dBodyID body, const Frame& f, const Eigen::Vector3d& com) {
  const Eigen::Vector3d p = f.o + f.R * com;
  dBodySetPosition(body, p.x(), p.y(), p.z());
  dMatrix3 R;
  to_ode(f.R, R);
  dBodySetRotation(body, R);
  dBodySetLinearVel(body, 0, 0, 0);
  dBodySetAngularVel(body, 0, 0, 0);
}

const LinkInertia& link_inertia(const LegParams& leg, int j) {
  return j == 0 ? leg.abad : (j == 1 ? leg.thigh : leg.shank);
}

}  // namespace

// ------------------------------------------------------------------------------------------------------------

Simulator::Simulator(const RobotModel& model, const Scenario& scenario, uint64_t seed, const SimOptions& options)
    : model_(model), scenario_(scenario), options_(options), seed_(seed) {
  if (!(options_.dt_s > 0.0 && options_.dt_s <= 0.01))
    throw SimError("simulator: time step must be in (0, 0.01] s");
  if (!(options_.friction_speed_rad_s > 0.0)) throw SimError("simulator: friction_speed_rad_s must be > 0");
  if (options_.quickstep_iterations < 1) throw SimError("simulator: quickstep_iterations must be >= 1");
  if (model_.num_legs() != 4 && options_.with_legs)
    throw SimError("simulator: the robot '" + model_.name + "' has " + std::to_string(model_.num_legs()) +
                   " legs; the simulator builds quadrupeds (4)");
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  build();
  reset(seed);
}

Simulator::~Simulator() {
  if (w_) {
    dJointGroupDestroy(w_->contact_group);
    for (dGeomID g : w_->terrain_geoms) dGeomDestroy(g);
    if (w_->ray) dGeomDestroy(w_->ray);
    if (w_->heightfield) dGeomHeightfieldDataDestroy(w_->heightfield);
    dSpaceDestroy(w_->robot_space);
    dSpaceDestroy(w_->terrain_space);
    dWorldDestroy(w_->world);
  }
  dCloseODE();
}

void Simulator::build() {
  w_ = std::make_unique<World>();
  World& w = *w_;
  w.scenario = &scenario_;
  w.dt = options_.dt_s;
  w.num_legs = options_.with_legs ? 4 : 0;
  w.world = dWorldCreate();
  const Eigen::Vector3d g = options_.gravity ? scenario_.gravity_W : Eigen::Vector3d::Zero();
  dWorldSetGravity(w.world, g.x(), g.y(), g.z());
  // Constraint-level (joint limits, welds) softness; contacts carry their own ERP/CFM.
  dWorldSetERP(w.world, 0.2);
  dWorldSetCFM(w.world, 1e-9);
  dWorldSetContactSurfaceLayer(w.world, 0.0);
  dWorldSetContactMaxCorrectingVel(w.world, 10.0);
  dWorldSetQuickStepNumIterations(w.world, options_.quickstep_iterations);
  dWorldSetAutoDisableFlag(w.world, 0);
  w.robot_space = dSimpleSpaceCreate(nullptr);
  w.terrain_space = dSimpleSpaceCreate(nullptr);
  dSpaceSetCleanup(w.robot_space, 1);
  dSpaceSetCleanup(w.terrain_space, 0);
  w.contact_group = dJointGroupCreate(0);

  // ---- terrain ----
  auto add_terrain = [&](dGeomID geom) {
    dGeomSetCategoryBits(geom, kTerrainCategory);
    dGeomSetCollideBits(geom, kRobotCategory);
    w.terrain_geoms.push_back(geom);
  };
  double plane_z = 0.0;
  if (scenario_.terrain == TerrainType::kRough) plane_z = -0.002;  // below the height field's lowest point
  if (scenario_.platform.enabled)
    plane_z = std::min(plane_z, scenario_.platform.top_z_m - scenario_.platform.size_m.z() -
                                    std::abs(scenario_.platform.amplitude_m.z()) - 0.01);
  if (scenario_.terrain == TerrainType::kSlope) {
    const double a = scenario_.slope_angle_rad;
    add_terrain(dCreatePlane(w.terrain_space, -std::sin(a), 0.0, std::cos(a), 0.0));
  } else {
    add_terrain(dCreatePlane(w.terrain_space, 0, 0, 1, plane_z));
  }
  std::vector<Box> boxes = scenario_.blocks;
  if (scenario_.terrain == TerrainType::kStairs) {
    const StairsSpec& st = scenario_.stairs;
    for (int i = 0; i < st.num_steps; ++i) {
      const double top = (i + 1) * st.step_height_m;
      const double depth = (i + 1 == st.num_steps) ? 1.0 : st.step_depth_m;  // the last step is a landing
      Box b;
      b.size_m = {depth, st.width_m, top};
      b.center_W = {st.start_x_m + i * st.step_depth_m + depth / 2, 0.0, top / 2};
      boxes.push_back(b);
    }
  }
  for (const Box& b : boxes) {
    const dGeomID geom = dCreateBox(w.terrain_space, b.size_m.x(), b.size_m.y(), b.size_m.z());
    dGeomSetPosition(geom, b.center_W.x(), b.center_W.y(), b.center_W.z());
    dMatrix3 R;
    to_ode(rot_z(b.yaw_rad), R);
    dGeomSetRotation(geom, R);
    add_terrain(geom);
  }
  if (scenario_.terrain == TerrainType::kRough) {
    const RoughSpec& r = scenario_.rough;
    w.hf_samples = static_cast<int>(std::round(r.size_m / r.cell_m)) + 1;
    w.heights.resize(static_cast<size_t>(w.hf_samples) * w.hf_samples);
    std::mt19937_64 terrain_rng(r.seed);
    std::uniform_real_distribution<double> u(0.0, r.amplitude_m);
    for (double& h : w.heights) h = u(terrain_rng);
    w.heightfield = dGeomHeightfieldDataCreate();
    const double side = (w.hf_samples - 1) * r.cell_m;
    dGeomHeightfieldDataBuildDouble(w.heightfield, w.heights.data(), 0, side, side, w.hf_samples, w.hf_samples,
                                    1.0, 0.0, 0.05, 0);
    dGeomHeightfieldDataSetBounds(w.heightfield, 0.0, r.amplitude_m);
    const dGeomID hf = dCreateHeightfield(w.terrain_space, w.heightfield, 1);
    // ODE height fields are y-up: local (x, y, z) -> world (x, -z, y).
    dMatrix3 R;
    to_ode(rot_x(M_PI / 2), R);
    dGeomSetRotation(hf, R);
    add_terrain(hf);
  }
  if (scenario_.platform.enabled) {
    const ShakingPlatform& p = scenario_.platform;
    w.platform = dBodyCreate(w.world);
    dBodySetKinematic(w.platform);
    w.platform_rest_W = {0.0, 0.0, p.top_z_m - p.size_m.z() / 2};
    const dGeomID geom = dCreateBox(w.terrain_space, p.size_m.x(), p.size_m.y(), p.size_m.z());
    dGeomSetBody(geom, w.platform);
    add_terrain(geom);
  }

  w.ray = dCreateRay(nullptr, 1.0);

  // ---- robot, built at the origin with q = 0 so that every hinge angle reads 0 there ----
  w.trunk = dBodyCreate(w.world);
  set_body_mass(w.trunk, model_.trunk, Eigen::Vector3d::Zero());
  set_body_pose(w.trunk, Frame{}, model_.trunk.com);
  w.trunk_geom = dCreateBox(w.robot_space, model_.trunk_size.x(), model_.trunk_size.y(), model_.trunk_size.z());
  dGeomSetBody(w.trunk_geom, w.trunk);
  dGeomSetOffsetPosition(w.trunk_geom, -model_.trunk.com.x(), -model_.trunk.com.y(), -model_.trunk.com.z());
  // Tags first, in storage that never moves: every robot geom points at its own.
  w.tags.reserve(1 + 3 * w.num_legs);
  auto robot_geom = [&](dGeomID g, Part part, int leg) {
    w.tags.push_back({part, leg});
    dGeomSetData(g, &w.tags.back());
    dGeomSetCategoryBits(g, kRobotCategory);
    dGeomSetCollideBits(g, kTerrainCategory | kRobotCategory);
  };
  robot_geom(w.trunk_geom, Part::kTrunk, -1);
  for (int l = 0; l < w.num_legs; ++l) {
    const LegParams& leg = model_.legs[l];
    const Frame abad{Eigen::Matrix3d::Identity(), leg.hip_B};
    const Frame thigh = abad.child(Eigen::Matrix3d::Identity(), {0, leg.side * leg.l_abad, 0});
    const Frame shank = thigh.child(Eigen::Matrix3d::Identity(), {0, leg.side * leg.knee_y_offset, -leg.l_hip});
    const Frame frames[3] = {abad, thigh, shank};
    const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()};
    dBodyID parent = w.trunk;
    for (int j = 0; j < 3; ++j) {
      const dBodyID body = dBodyCreate(w.world);
      const double reflected = leg.gear_ratio[j] * leg.gear_ratio[j] * leg.rotor_inertia[j];
      set_body_mass(body, link_inertia(leg, j), reflected * axes[j]);
      set_body_pose(body, frames[j], link_inertia(leg, j).com);
      const dJointID h = dJointCreateHinge(w.world, nullptr);
      dJointAttach(h, body, parent);  // body1 = child: the angle and torque are the child's about the axis
      dJointSetHingeAnchor(h, frames[j].o.x(), frames[j].o.y(), frames[j].o.z());
      dJointSetHingeAxis(h, axes[j].x(), axes[j].y(), axes[j].z());
      const double lim = M_PI - 1e-3;  // ODE stops must lie inside (-pi, pi)
      dJointSetHingeParam(h, dParamLoStop, std::max(leg.q_min[j], -lim));
      dJointSetHingeParam(h, dParamHiStop, std::min(leg.q_max[j], lim));
      if (options_.joint_friction == JointFriction::kConstraint) {
        dJointSetHingeParam(h, dParamVel, 0.0);
        dJointSetHingeParam(h, dParamFMax, leg.dry_friction[j]);
      }
      w.hinges[3 * l + j] = h;
      w.links[l][j] = body;
      parent = body;
    }
    const dGeomID foot = dCreateSphere(w.robot_space, leg.foot_radius);
    dGeomSetBody(foot, w.links[l][2]);
    const Eigen::Vector3d off = Eigen::Vector3d(0, 0, -leg.l_knee) - leg.shank.com;
    dGeomSetOffsetPosition(foot, off.x(), off.y(), off.z());
    robot_geom(foot, Part::kFoot, l);
    w.feet[l] = foot;
    // Capsules along the links' z axes: the thigh from hip to knee, the shank from the knee to two foot radii
    // above the foot's centre (the foot and its mount are the sphere: a contact at the shank's tip is the
    // foot's).  A zero radius: that link does not collide.
    const double shank_len = std::max(0.0, leg.l_knee - 2.0 * leg.foot_radius - leg.shank_radius);
    const double radius[2] = {leg.thigh_radius, leg.shank_radius}, length[2] = {leg.l_hip, shank_len};
    for (int j = 1; j <= 2; ++j) {
      if (radius[j - 1] <= 0.0 || length[j - 1] <= 0.0) continue;
      const dGeomID cap = dCreateCapsule(w.robot_space, radius[j - 1], length[j - 1]);
      dGeomSetBody(cap, w.links[l][j]);
      const Eigen::Vector3d c = Eigen::Vector3d(0, 0, -0.5 * length[j - 1]) - link_inertia(leg, j).com;
      dGeomSetOffsetPosition(cap, c.x(), c.y(), c.z());
      robot_geom(cap, j == 1 ? Part::kThigh : Part::kShank, l);
    }
  }
}

std::string ground_contact_name(const Truth& t, const RobotModel& model) {
  if (t.trunk_ground_contact) return "trunk";
  for (int l = 0; l < model.num_legs() && l < 4; ++l) {
    if (t.thigh_ground_contact[l]) return model.legs[l].name + " thigh";
    if (t.shank_ground_contact[l]) return model.legs[l].name + " shank";
  }
  return {};
}

double Simulator::terrain_height(double x, double y) const {
  const Scenario& s = scenario_;
  double h = 0.0;
  if (s.terrain == TerrainType::kSlope) h = x * std::tan(s.slope_angle_rad);
  if (s.terrain == TerrainType::kRough && w_->hf_samples > 1) {
    const double c = s.rough.cell_m, half = 0.5 * (w_->hf_samples - 1) * c;
    // Local height-field coordinates: x along x, z = -y; the cell's highest sample (never below the surface).
    const double lx = (x + half) / c, lz = (-y + half) / c;
    if (lx >= 0 && lz >= 0 && lx <= w_->hf_samples - 1 && lz <= w_->hf_samples - 1) {
      const int i0 = static_cast<int>(lx), j0 = static_cast<int>(lz);
      double m = 0.0;
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di) {
          const int i = std::min(i0 + di, w_->hf_samples - 1), j = std::min(j0 + dj, w_->hf_samples - 1);
          m = std::max(m, w_->heights[static_cast<size_t>(j) * w_->hf_samples + i]);
        }
      h = m;
    }
  }
  std::vector<Box> boxes = s.blocks;
  if (s.terrain == TerrainType::kStairs)
    for (int i = 0; i < s.stairs.num_steps; ++i) {
      const double top = (i + 1) * s.stairs.step_height_m;
      const double depth = (i + 1 == s.stairs.num_steps) ? 1.0 : s.stairs.step_depth_m;
      boxes.push_back({{s.stairs.start_x_m + i * s.stairs.step_depth_m + depth / 2, 0.0, top / 2},
                       {depth, s.stairs.width_m, top}, 0.0});
    }
  for (const Box& b : boxes) {
    const Eigen::Vector3d local = rot_z(-b.yaw_rad) * (Eigen::Vector3d(x, y, 0) - b.center_W);
    if (std::abs(local.x()) <= b.size_m.x() / 2 && std::abs(local.y()) <= b.size_m.y() / 2)
      h = std::max(h, b.center_W.z() + b.size_m.z() / 2);
  }
  if (s.platform.enabled && std::abs(x) <= s.platform.size_m.x() / 2 && std::abs(y) <= s.platform.size_m.y() / 2)
    h = std::max(h, s.platform.top_z_m);
  return h;
}

double Simulator::surface_height(double x, double y) const {
  constexpr double kTop = 1e3;
  World& w = *w_;
  dGeomRaySetLength(w.ray, 2 * kTop);
  dGeomRaySet(w.ray, x, y, kTop, 0.0, 0.0, -1.0);
  dGeomRaySetFirstContact(w.ray, 0);
  dGeomRaySetClosestHit(w.ray, 1);
  double h = -std::numeric_limits<double>::infinity();
  for (dGeomID g : w.terrain_geoms) {
    dContactGeom c[kMaxContactsPerPair];
    const int n = dCollide(w.ray, g, kMaxContactsPerPair, c, sizeof(dContactGeom));
    for (int i = 0; i < n; ++i) h = std::max(h, static_cast<double>(c[i].pos[2]));
  }
  return h;
}

std::array<double, 12> Simulator::stance_joint_angles(double height_m) const {
  std::array<double, 12> q{};
  for (int l = 0; l < std::min(4, model_.num_legs()); ++l) {
    const LegParams& leg = model_.legs[l];
    const double l1 = leg.l_hip, l2 = leg.l_knee;
    const double L = std::clamp(height_m + leg.hip_B.z() - leg.foot_radius, std::abs(l1 - l2) + 1e-3,
                                l1 + l2 - 1e-4);
    const double c2 = std::clamp((L * L - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1.0, 1.0);
    const double q2 = std::acos(c2);  // knee > 0: knee-backward branch
    const double q1 = -std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
    q[3 * l + 0] = 0.0;
    q[3 * l + 1] = q1;
    q[3 * l + 2] = q2;
  }
  return q;
}

void Simulator::set_configuration(const Eigen::Vector3d& p_W, const Eigen::Vector4d& quat_WB,
                                  const std::array<double, 12>& q) {
  World& w = *w_;
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(quat_WB[0], quat_WB[1], quat_WB[2], quat_WB[3]).normalized().toRotationMatrix();
  const Frame trunk{R, p_W - R * model_.trunk.com};
  set_body_pose(w.trunk, trunk, model_.trunk.com);
  for (int l = 0; l < w.num_legs; ++l) {
    const LegParams& leg = model_.legs[l];
    const Frame abad = trunk.child(rot_x(q[3 * l]), leg.hip_B);
    const Frame thigh = abad.child(rot_y(q[3 * l + 1]), {0, leg.side * leg.l_abad, 0});
    const Frame shank = thigh.child(rot_y(q[3 * l + 2]), {0, leg.side * leg.knee_y_offset, -leg.l_hip});
    set_body_pose(w.links[l][0], abad, leg.abad.com);
    set_body_pose(w.links[l][1], thigh, leg.thigh.com);
    set_body_pose(w.links[l][2], shank, leg.shank.com);
  }
  if (options_.fixed_base) {
    if (w.base_weld) dJointDestroy(w.base_weld);
    w.base_weld = dJointCreateFixed(w.world, nullptr);
    dJointAttach(w.base_weld, w.trunk, nullptr);
    dJointSetFixed(w.base_weld);
  }
  v_prev_W_.setZero();
  update_readout(false);
}

void Simulator::set_joint_configuration(const std::array<double, 12>& q) {
  const dReal* qt = dBodyGetQuaternion(w_->trunk);
  set_configuration(vec(dBodyGetPosition(w_->trunk)), Eigen::Vector4d(qt[0], qt[1], qt[2], qt[3]), q);
}

void Simulator::set_stance_pose(double height_m, double drop_height_m) {
  const InitialState& in = scenario_.initial;
  const Eigen::Matrix3d Rz = rot_z(in.yaw_rad);
  const std::array<double, 12> q = stance_joint_angles(height_m);
  const Eigen::Vector3d base(in.position_xy_W.x(), in.position_xy_W.y(), 0.0);
  double ground = terrain_height(base.x(), base.y());
  if (options_.fixed_base) {
    ground += options_.fixed_base_height_m - height_m;
  } else {
    for (int l = 0; l < w_->num_legs; ++l) {
      const Eigen::Vector3d foot =
          base + Rz * foot_position_body(model_.legs[l], Eigen::Vector3d(q[3 * l], q[3 * l + 1], q[3 * l + 2]));
      ground = std::max(ground, terrain_height(foot.x(), foot.y()));
    }
  }
  const Eigen::Vector3d origin = base + Eigen::Vector3d(0, 0, ground + height_m + drop_height_m);
  const Eigen::Quaterniond qz(Rz);
  set_configuration(origin + Rz * model_.trunk.com, Eigen::Vector4d(qz.w(), qz.x(), qz.y(), qz.z()), q);
}

void Simulator::set_velocity(const Eigen::Vector3d& v_W, const Eigen::Vector3d& omega_B) {
  if (options_.fixed_base) return;
  World& w = *w_;
  const Eigen::Matrix3d R = from_ode(dBodyGetRotation(w.trunk));
  const Eigen::Vector3d omega_W = R * omega_B;
  const Eigen::Vector3d p0 = vec(dBodyGetPosition(w.trunk));
  auto set = [&](dBodyID b) {
    const Eigen::Vector3d v = v_W + omega_W.cross(vec(dBodyGetPosition(b)) - p0);
    dBodySetLinearVel(b, v.x(), v.y(), v.z());
    dBodySetAngularVel(b, omega_W.x(), omega_W.y(), omega_W.z());
  };
  set(w.trunk);
  for (int l = 0; l < w.num_legs; ++l)
    for (int j = 0; j < 3; ++j) set(w.links[l][j]);
  v_prev_W_ = v_W;
  update_readout(false);
}

void Simulator::place_initial() {
  const InitialState& in = scenario_.initial;
  if (options_.with_legs) {
    set_stance_pose(model_.nominal_body_height, in.drop_height_m);
  } else {
    const Eigen::Vector3d base(in.position_xy_W.x(), in.position_xy_W.y(), 0.0);
    const Eigen::Quaterniond qz(rot_z(in.yaw_rad));
    const double z = terrain_height(base.x(), base.y()) + model_.trunk_size.z() / 2 + in.drop_height_m +
                     (options_.fixed_base ? options_.fixed_base_height_m : 0.0);
    set_configuration(base + Eigen::Vector3d(0, 0, z) + model_.trunk.com,
                      Eigen::Vector4d(qz.w(), qz.x(), qz.y(), qz.z()), {});
  }
  set_velocity(in.v_W, in.omega_B);
  v_prev_W_ = in.v_W;
}

void Simulator::reset() { reset(seed_); }

void Simulator::reset(uint64_t seed) {
  seed_ = seed;
  rng_.seed(seed);
  w_->ode_rand_state = static_cast<unsigned long>(seed ^ 0x9e3779b97f4a7c15ULL);
  w_->num_forces = 0;
  w_->num_feedback = 0;
  dJointGroupEmpty(w_->contact_group);
  error_.clear();
  diverged_ = false;
  clamped_torques_ = 0;
  next_disturbance_ = 0;
  truth_ = Truth{};
  sensors_ = Sensors{};
  if (w_->platform) {
    dBodySetPosition(w_->platform, w_->platform_rest_W.x(), w_->platform_rest_W.y(), w_->platform_rest_W.z());
    dBodySetLinearVel(w_->platform, 0, 0, 0);
  }
  place_initial();
  update_readout(true);
}

double Simulator::total_mass_kg() const {
  double m = model_.trunk.mass;
  for (int l = 0; l < w_->num_legs; ++l) {
    const LegParams& leg = model_.legs[l];
    m += leg.abad.mass + leg.thigh.mass + leg.shank.mass;
  }
  return m;
}

// ---- disturbances ----

void Simulator::apply_trunk_impulse(const Eigen::Vector3d& impulse_W, const Eigen::Vector3d& point_B) {
  if (!impulse_W.allFinite() || !point_B.allFinite()) throw SimError("trunk impulse: non-finite input");
  World& w = *w_;
  if (w.num_forces >= kMaxPendingForces) throw SimError("trunk impulse: too many pending disturbances");
  w.forces[w.num_forces++] = {w.trunk, impulse_W / options_.dt_s, point_B - model_.trunk.com, 1};
}

void Simulator::apply_trunk_force(const Eigen::Vector3d& force_W, const Eigen::Vector3d& point_B,
                                  double duration_s) {
  if (!force_W.allFinite() || !point_B.allFinite() || !std::isfinite(duration_s) || duration_s < 0)
    throw SimError("trunk force: non-finite input or negative duration");
  World& w = *w_;
  if (w.num_forces >= kMaxPendingForces) throw SimError("trunk force: too many pending disturbances");
  const auto steps = static_cast<int64_t>(std::llround(duration_s / options_.dt_s));
  w.forces[w.num_forces++] = {w.trunk, force_W, point_B - model_.trunk.com, std::max<int64_t>(steps, 1)};
}

void Simulator::apply_link_impulse(int leg, LegLink link, const Eigen::Vector3d& impulse_W,
                                   const Eigen::Vector3d& point_L) {
  if (!impulse_W.allFinite() || !point_L.allFinite()) throw SimError("link impulse: non-finite input");
  World& w = *w_;
  if (leg < 0 || leg >= w.num_legs) throw SimError("link impulse: leg index " + std::to_string(leg) + " out of range");
  if (w.num_forces >= kMaxPendingForces) throw SimError("link impulse: too many pending disturbances");
  const int j = static_cast<int>(link);
  w.forces[w.num_forces++] = {w.links[leg][j], impulse_W / options_.dt_s,
                              point_L - link_inertia(model_.legs[leg], j).com, 1};
}

Eigen::Vector3d Simulator::link_com_L(int leg, LegLink link) const {
  if (leg < 0 || leg >= w_->num_legs) throw SimError("link_com_L: leg index " + std::to_string(leg) + " out of range");
  return link_inertia(model_.legs[leg], static_cast<int>(link)).com;
}

void Simulator::apply_scheduled_disturbances() {
  const auto& list = scenario_.disturbances;
  const double t = truth_.time_s + 1e-9;
  while (next_disturbance_ < list.size() && list[next_disturbance_].time_s <= t) {
    const Disturbance& d = list[next_disturbance_++];
    switch (d.type) {
      case DisturbanceType::kTrunkImpulse: apply_trunk_impulse(d.vector_W, d.point); break;
      case DisturbanceType::kTrunkForce: apply_trunk_force(d.vector_W, d.point, d.duration_s); break;
      case DisturbanceType::kLinkImpulse:
        if (d.leg < w_->num_legs) apply_link_impulse(d.leg, d.link, d.vector_W, d.point);
        break;
    }
  }
}

// ---- the step ----

StepStatus Simulator::step(const double tau[12]) {
  if (diverged_) return StepStatus::kDiverged;
  World& w = *w_;
  const int nj = 3 * w.num_legs;
  for (int i = 0; i < nj; ++i) {
    if (!std::isfinite(tau[i])) {
      std::ostringstream os;
      os << "refused: non-finite torque tau[" << i << "] = " << tau[i] << " at step " << truth_.step;
      error_ = os.str();
      return StepStatus::kInvalidInput;
    }
  }
  error_.clear();
  apply_scheduled_disturbances();
  // Joint torques: the actuator limit, then viscous damping.
  for (int i = 0; i < nj; ++i) {
    const LegParams& leg = model_.legs[i / 3];
    const double lim = leg.tau_max[i % 3];
    double t = tau[i];
    if (std::abs(t) > lim) {
      t = std::copysign(lim, t);
      ++clamped_torques_;
    }
    truth_.tau_applied[i] = t;
    const double qd = dJointGetHingeAngleRate(w.hinges[i]);
    t -= leg.damping[i % 3] * qd;
    if (options_.joint_friction == JointFriction::kRegularized)
      t -= leg.dry_friction[i % 3] * std::tanh(qd / options_.friction_speed_rad_s);
    dJointAddHingeTorque(w.hinges[i], t);
  }
  for (int k = 0; k < w.num_forces;) {
    World::PendingForce& f = w.forces[k];
    dBodyAddForceAtRelPos(f.body, f.force_W.x(), f.force_W.y(), f.force_W.z(), f.rel_pos.x(), f.rel_pos.y(),
                          f.rel_pos.z());
    if (--f.steps_left <= 0) {
      f = w.forces[--w.num_forces];
    } else {
      ++k;
    }
  }
  if (w.platform) {
    const ShakingPlatform& p = scenario_.platform;
    const double om = 2 * M_PI * p.frequency_hz, t = truth_.time_s;
    const Eigen::Vector3d pos = w.platform_rest_W + p.amplitude_m * std::sin(om * t);
    // Velocity at the step's midpoint makes the integrated position land on the trajectory.
    const Eigen::Vector3d vel = p.amplitude_m * om * std::cos(om * (t + 0.5 * options_.dt_s));
    dBodySetPosition(w.platform, pos.x(), pos.y(), pos.z());
    dBodySetLinearVel(w.platform, vel.x(), vel.y(), vel.z());
  }
  // Contacts.
  w.num_feedback = 0;
  w.foot_contact.fill(false);
  w.trunk_contact = false;
  w.thigh_contact.fill(false);
  w.shank_contact.fill(false);
  w.self_contacts = 0;
  w.max_depth = 0.0;
  dSpaceCollide2(reinterpret_cast<dGeomID>(w.robot_space), reinterpret_cast<dGeomID>(w.terrain_space), &w,
                 &near_callback);
  if (options_.self_collisions) dSpaceCollide(w.robot_space, &w, &self_callback);
  int ok = 1;
  if (options_.solver == StepSolver::kQuickStep) {
    dRandSetSeed(w.ode_rand_state);
    ok = dWorldQuickStep(w.world, options_.dt_s);
    w.ode_rand_state = dRandGetSeed();
  } else {
    ok = dWorldStep(w.world, options_.dt_s);
  }
  ++truth_.step;
  truth_.time_s = truth_.step * options_.dt_s;
  if (!ok) {
    diverged_ = true;
    error_ = "diverged: ODE failed to step (out of memory) at step " + std::to_string(truth_.step);
    dJointGroupEmpty(w.contact_group);
    return StepStatus::kDiverged;
  }
  if (!check_finite_and_bounded()) {
    diverged_ = true;
    dJointGroupEmpty(w.contact_group);
    return StepStatus::kDiverged;
  }
  update_readout(true);
  dJointGroupEmpty(w.contact_group);
  return StepStatus::kOk;
}

bool Simulator::check_finite_and_bounded() {
  World& w = *w_;
  auto check = [&](dBodyID b, auto name) {
    const Eigen::Vector3d p = vec(dBodyGetPosition(b)), v = vec(dBodyGetLinearVel(b)),
                          om = vec(dBodyGetAngularVel(b));
    const bool finite = p.allFinite() && v.allFinite() && om.allFinite();
    if (finite && v.norm() <= options_.max_speed_m_s && om.norm() <= options_.max_angular_speed_rad_s)
      return true;
    // Only a failure formats a message: the good path neither allocates nor prints.
    std::ostringstream os;
    os << "diverged at step " << truth_.step << " (t = " << truth_.time_s << " s): body '" << name() << "' ";
    if (!finite) {
      os << "has a non-finite state";
    } else if (v.norm() > options_.max_speed_m_s) {
      os << "moves at " << v.norm() << " m/s (limit " << options_.max_speed_m_s << ")";
    } else {
      os << "spins at " << om.norm() << " rad/s (limit " << options_.max_angular_speed_rad_s << ")";
    }
    error_ = os.str();
    return false;
  };
  if (!check(w.trunk, [] { return std::string("trunk"); })) return false;
  static const char* const kLink[3] = {"abad", "thigh", "shank"};
  for (int l = 0; l < w.num_legs; ++l)
    for (int j = 0; j < 3; ++j)
      if (!check(w.links[l][j], [&] { return model_.legs[l].name + " " + kLink[j]; })) return false;
  return true;
}

void Simulator::update_readout(bool with_sensor_noise) {
  World& w = *w_;
  Truth& t = truth_;
  const Eigen::Matrix3d R = from_ode(dBodyGetRotation(w.trunk));
  const dReal* qt = dBodyGetQuaternion(w.trunk);
  t.p_W = vec(dBodyGetPosition(w.trunk));
  t.quat_WB = {qt[0], qt[1], qt[2], qt[3]};
  t.v_W = vec(dBodyGetLinearVel(w.trunk));
  t.omega_B = R.transpose() * vec(dBodyGetAngularVel(w.trunk));
  double m = model_.trunk.mass;
  Eigen::Vector3d mp = m * t.p_W, mv = m * t.v_W;
  for (int l = 0; l < w.num_legs; ++l) {
    for (int j = 0; j < 3; ++j) {
      const int i = 3 * l + j;
      t.q[i] = dJointGetHingeAngle(w.hinges[i]);
      t.qd[i] = dJointGetHingeAngleRate(w.hinges[i]);
      const double mj = link_inertia(model_.legs[l], j).mass;
      m += mj;
      mp += mj * vec(dBodyGetPosition(w.links[l][j]));
      mv += mj * vec(dBodyGetLinearVel(w.links[l][j]));
    }
    t.p_foot_W[l] = vec(dGeomGetPosition(w.feet[l]));
    t.f_foot_W[l].setZero();
    t.contact[l] = w.foot_contact[l];
    t.thigh_ground_contact[l] = w.thigh_contact[l];
    t.shank_ground_contact[l] = w.shank_contact[l];
  }
  t.trunk_ground_contact = w.trunk_contact;
  t.self_contacts = w.self_contacts;
  t.com_W = mp / m;
  t.v_com_W = mv / m;
  for (int k = 0; k < w.num_feedback; ++k) t.f_foot_W[w.feedback_foot[k]] += vec(w.feedback[k].f1);
  t.max_penetration_m = w.max_depth;

  Sensors& s = sensors_;
  const Eigen::Vector3d g = options_.gravity ? scenario_.gravity_W : Eigen::Vector3d::Zero();
  const Eigen::Vector3d a_W = t.step > 0 ? Eigen::Vector3d((t.v_W - v_prev_W_) / options_.dt_s)
                                         : Eigen::Vector3d::Zero();
  v_prev_W_ = t.v_W;
  s.step = t.step;
  s.time_s = t.time_s;
  s.accel_B = R.transpose() * (a_W - g);
  s.gyro_B = t.omega_B;
  s.quat_WB = t.quat_WB;
  s.q = t.q;
  s.qd = t.qd;
  if (!with_sensor_noise) return;
  const SensorNoise& n = scenario_.noise;
  std::normal_distribution<double> unit(0.0, 1.0);
  auto noise3 = [&](double std_dev) {
    // Draws are made even at zero noise, so the random sequence does not depend on which noises are on.
    const Eigen::Vector3d z(unit(rng_), unit(rng_), unit(rng_));
    return Eigen::Vector3d(std_dev * z);
  };
  s.accel_B += n.accel_bias_B + noise3(n.accel_noise_std);
  s.gyro_B += n.gyro_bias_B + noise3(n.gyro_noise_std);
  const Eigen::Vector3d dtheta = noise3(n.quat_noise_std_rad);
  Eigen::Quaterniond qn(t.quat_WB[0], t.quat_WB[1], t.quat_WB[2], t.quat_WB[3]);
  if (dtheta.norm() > 0) qn = qn * Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized()));
  s.quat_WB = {qn.w(), qn.x(), qn.y(), qn.z()};
  for (int i = 0; i < 3 * w.num_legs; ++i) {
    s.q[i] += n.q_noise_std_rad * unit(rng_);
    s.qd[i] += n.qd_noise_std_rad_s * unit(rng_);
  }
}

}  // namespace sim
}  // namespace cheetah
