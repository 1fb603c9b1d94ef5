// cheetah-ctrl's logic without the process: bus addresses and options, the operator link and its heartbeat,
// message builders against the project's validators, the status accumulator, and the closed loop of the
// controller core, the CAN legs and the leg-board firmware over in-memory buses around the ODE simulator
// (stand-up, lockstep RPC latency, a silent leg board -> damping within 50 ms, heartbeat loss -> stand,
// e-stop -> damping, a non-finite IMU sample -> damping, never a NaN on the bus).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "apps/common/cli_args.h"
#include "apps/common/lcm_validate.h"
#include "apps/controller/can_legs.h"
#include "apps/controller/control_core.h"
#include "apps/controller/ctrl_options.h"
#include "apps/controller/messages.h"
#include "apps/controller/operator_link.h"
#include "apps/controller/sim_clock_scheduler.h"
#include "heuristics/heuristic_params.h"
#include "rpc/rpc_config.h"
#include "sim_ode/scenario.h"
#include "sim_ode/simulator.h"

extern "C" {
#include "legboard/legboard.h"
}

namespace cheetah::ctrl_app {
namespace {

using control::Mode;

TEST(LegBusAddresses, FirstBusCountsUp) {
  EXPECT_EQ(leg_bus_addresses("udp:can0"), (std::vector<std::string>{"udp:can0", "udp:can1", "udp:can2", "udp:can3"}));
  EXPECT_EQ(leg_bus_addresses("socketcan:vcan4"),
            (std::vector<std::string>{"socketcan:vcan4", "socketcan:vcan5", "socketcan:vcan6", "socketcan:vcan7"}));
  EXPECT_EQ(leg_bus_addresses("udp:bus8@17620"),
            (std::vector<std::string>{"udp:bus8@17620", "udp:bus9@17621", "udp:bus10@17622", "udp:bus11@17623"}));
  EXPECT_EQ(leg_bus_addresses("udp:a1,udp:b,mem:c,socketcan:d").size(), 4u);
  EXPECT_EQ(leg_bus_addresses("udp:can0@10.0.0.2:17600"),
            (std::vector<std::string>{"udp:can0@10.0.0.2:17600", "udp:can1@10.0.0.2:17601", "udp:can2@10.0.0.2:17602",
                                      "udp:can3@10.0.0.2:17603"}));
  EXPECT_EQ(leg_bus_addresses("udp:can0@10.0.0.2:17600/10.0.0.1:17700"),
            (std::vector<std::string>{"udp:can0@10.0.0.2:17600/10.0.0.1:17700", "udp:can1@10.0.0.2:17601/10.0.0.1:17701",
                                      "udp:can2@10.0.0.2:17602/10.0.0.1:17702", "udp:can3@10.0.0.2:17603/10.0.0.1:17703"}));
}

TEST(LegBusAddresses, BadSpecsAreRefused) {
  EXPECT_THROW(leg_bus_addresses("udp:can"), std::invalid_argument);
  EXPECT_THROW(leg_bus_addresses("udp:a,udp:b"), std::invalid_argument);
  EXPECT_THROW(leg_bus_addresses("udp:a,,udp:c,udp:d"), std::invalid_argument);
  EXPECT_THROW(leg_bus_addresses("udp:can0@x"), std::invalid_argument);
  EXPECT_THROW(leg_bus_addresses("udp:can0@10.0.0.2:80"), std::invalid_argument);
  EXPECT_THROW(leg_bus_addresses("udp:can@10.0.0.2:17600"), std::invalid_argument);
  EXPECT_THROW(leg_bus_addresses("udp:can0@10.0.0.2:65534"), std::invalid_argument);
  EXPECT_THROW(leg_bus_addresses("socketcan:can0@10.0.0.2:17600"), std::invalid_argument);
  try {
    leg_bus_addresses("udp:can0@10.0.0.2:17600/bad_host");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad listening address 'bad_host'"), std::string::npos) << e.what();
  }
}

NodeOptions parse(std::vector<const char*> args) {
  args.insert(args.begin(), "cheetah-ctrl");
  return parse_ctrl_options(static_cast<int>(args.size()), args.data());
}

TEST(CtrlOptions, DefaultsAndValues) {
  const NodeOptions d = parse({});
  EXPECT_EQ(d.can[0], "udp:can0");
  EXPECT_FALSE(d.lockstep);
  EXPECT_DOUBLE_EQ(d.core.heartbeat_timeout_s, 0.5);
  EXPECT_LE(d.core.leg_silent_s, 0.05);
  // Real time: the loop at the top of SCHED_FIFO, the solver at normal priority (a busy SCHED_FIFO solver
  // sets off the kernel's real-time throttling); no CPU pinned.
  EXPECT_EQ(d.rt_priority, 90);
  EXPECT_EQ(d.solver_priority, 0);
  EXPECT_EQ(d.loop_cpus, "");
  EXPECT_EQ(d.solver_cpus, "");
  const NodeOptions o = parse({"--can", "socketcan:can0", "--lockstep", "--leg-silent-ms", "30", "--rt-priority", "0"});
  EXPECT_EQ(o.can[3], "socketcan:can3");
  EXPECT_TRUE(o.lockstep);
  EXPECT_DOUBLE_EQ(o.core.leg_silent_s, 0.03);
  EXPECT_EQ(o.rt_priority, 0);
  EXPECT_EQ(o.solver_priority, 0);  // lockstep: normal priority everywhere
  const NodeOptions p = parse({"--cpu", "1", "--solver-cpu", "0,2-3", "--solver-priority", "0"});
  EXPECT_EQ(p.loop_cpus, "1");
  EXPECT_EQ(p.solver_cpus, "0,2-3");
  EXPECT_EQ(p.solver_priority, 0);
}

TEST(CtrlOptions, BadValuesNameTheFlag) {
  EXPECT_THROW(parse({"--leg-silent-ms", "80"}), apps::CliError);  // beyond the 50 ms promise
  EXPECT_THROW(parse({"--rate-hz", "nan"}), apps::CliError);
  EXPECT_THROW(parse({"--firmware", "v9"}), apps::CliError);
  EXPECT_THROW(parse({"--lcm-url", "http://x"}), apps::CliError);
  EXPECT_THROW(parse({"--bogus"}), apps::CliError);
  EXPECT_THROW(parse({"--solver-priority", "100"}), apps::CliError);
  try {
    parse({"--solver-cpu", "0-x"});
    FAIL();
  } catch (const apps::CliError& e) {
    EXPECT_NE(std::string(e.what()).find("--solver-cpu"), std::string::npos) << e.what();
  }
  try {
    parse({"--heartbeat-timeout-s", "-1"});
    FAIL();
  } catch (const apps::CliError& e) {
    EXPECT_NE(std::string(e.what()).find("--heartbeat-timeout-s"), std::string::npos);
  }
}

operator_command_t command(int64_t seq, int8_t mode, double vx, const char* gait = "trot", bool estop = false) {
  operator_command_t m{};
  m.seq = seq;
  m.mode = mode;
  m.v_des_B[0] = vx;
  m.gait = gait;
  m.estop = estop;
  return m;
}

TEST(OperatorLink, PassiveUntilHeard) {
  OperatorLink link(0.5);
  EXPECT_EQ(link.input(10.0, 10.0).mode, Mode::kPassive);
  EXPECT_FALSE(link.heartbeat_lost(100.0, 100.0));
}

TEST(OperatorLink, HeartbeatLossStopsAndStands) {
  OperatorLink link(0.5);
  link.on_message(command(0, operator_command_t::MODE_LOCOMOTION, 0.8), 1.0, 1.0);
  control::OperatorInput in = link.input(1.49, 1.49);
  EXPECT_EQ(in.mode, Mode::kLocomotion);
  EXPECT_DOUBLE_EQ(in.v_des_B.x(), 0.8);
  EXPECT_EQ(in.gait->id, GaitId::kTrot);
  in = link.input(1.51, 1.51);
  EXPECT_TRUE(link.loss_just_detected());
  EXPECT_EQ(in.mode, Mode::kStand);
  EXPECT_DOUBLE_EQ(in.v_des_B.norm(), 0.0);
  EXPECT_EQ(in.gait->id, GaitId::kStand);
  link.input(1.6, 1.6);
  EXPECT_FALSE(link.loss_just_detected());  // once
  EXPECT_EQ(link.stats().heartbeat_losses, 1u);
  // Back: the operator's command again.
  link.on_message(command(1, operator_command_t::MODE_LOCOMOTION, 0.3), 2.0, 2.0);
  EXPECT_EQ(link.input(2.0, 2.0).mode, Mode::kLocomotion);
}

// Lockstep: the controller's clock is the simulator's.  A host that stalls everything (the wall clock runs on,
// the simulation does not) is not a lost operator; a dead operator while the simulation runs is.
TEST(OperatorLink, HeartbeatNeedsBothClocks) {
  OperatorLink link(0.5);
  link.on_message(command(0, operator_command_t::MODE_LOCOMOTION, 0.8), 10.0, 3.0);
  EXPECT_EQ(link.input(12.0, 3.1).mode, Mode::kLocomotion);  // 2 s of wall, 0.1 s of simulation
  EXPECT_FALSE(link.loss_just_detected());
  EXPECT_EQ(link.input(10.2, 3.9).mode, Mode::kLocomotion);  // simulation faster than real time
  const control::OperatorInput in = link.input(12.0, 3.6);   // both past 0.5 s
  EXPECT_TRUE(link.loss_just_detected());
  EXPECT_EQ(in.mode, Mode::kStand);
  EXPECT_DOUBLE_EQ(in.v_des_B.norm(), 0.0);
}

TEST(OperatorLink, EstopIsDampingAndStaysSoWithoutHeartbeat) {
  OperatorLink link(0.5);
  link.on_message(command(0, operator_command_t::MODE_LOCOMOTION, 0.5, "trot", true), 0.0, 0.0);
  EXPECT_EQ(link.input(0.1, 0.1).mode, Mode::kDamping);
  EXPECT_TRUE(link.input(0.1, 0.1).estop);
  EXPECT_EQ(link.input(5.0, 5.0).mode, Mode::kDamping);
  OperatorLink passive(0.5);
  passive.on_message(command(0, operator_command_t::MODE_PASSIVE, 0.0), 0.0, 0.0);
  EXPECT_EQ(passive.input(5.0, 5.0).mode, Mode::kPassive);  // loss never stands up a passive robot
}

TEST(OperatorLink, SequenceGapsAndRestarts) {
  OperatorLink link(0.5);
  link.on_message(command(5, 2, 0), 0.0, 0.0);
  link.on_message(command(6, 2, 0), 0.02, 0.02);
  link.on_message(command(9, 2, 0), 0.04, 0.04);
  link.on_message(command(0, 2, 0), 0.06, 0.06);
  EXPECT_EQ(link.stats().seq_gaps, 2u);
  EXPECT_EQ(link.stats().seq_restarts, 1u);
  EXPECT_EQ(link.stats().messages, 4u);
}

TEST(StatusAccumulator, RatesAndFractionsOverControllerTime) {
  StatusAccumulator acc;
  control::ControllerTelemetry tel;
  tel.mode = Mode::kLocomotion;
  tel.gait = GaitId::kTrot;
  for (int k = 0; k < 1000; ++k) {
    tel.fallback = k < 250;
    acc.add_tick(5.0 + k * 0.001, tel);
    if (k % 25 == 0) acc.add_plan(10.0 + (k % 50 == 0 ? 10.0 : 0.0));
  }
  StatusInputs in;
  in.leg_ok = {true, true, false, true};
  in.loop.deadline_misses_total = 3;
  in.message = "ok";
  controller_status_t s{};
  acc.build(tel, in, &s);
  EXPECT_NEAR(s.rpc_rate_hz, 40.0, 1e-6);
  EXPECT_NEAR(s.fallback_fraction, 0.25, 1e-9);
  EXPECT_NEAR(s.solve_ms_median, 20.0, 1e-9);
  EXPECT_EQ(s.mode, static_cast<int>(operator_command_t::MODE_LOCOMOTION));
  EXPECT_EQ(s.gait, "trot");
  EXPECT_EQ(s.leg_ok[2], 0);
  EXPECT_EQ(s.deadline_misses, 3);
  EXPECT_EQ(apps::message_problem(s), nullptr);
  // A new interval starts empty.
  acc.build(tel, in, &s);
  EXPECT_EQ(s.rpc_rate_hz, 0.0);
}

// ---- the closed loop: simulator, leg-board firmware on in-memory CAN, CanLegs, ControlCore ----

struct Rig {
  RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  control::ControllerConfig ccfg = control::load_controller_config("config/controller/mini_cheetah.yaml");
  rpc::RpcConfig rcfg = rpc::load_rpc_config(ccfg.rpc_config);
  HeuristicParams hp = load_heuristic_params(ccfg.heuristics);
  can_mem_hub* hub = can_mem_hub_create(4, 2, 64);
  std::array<can_transport*, 4> board_bus{};
  std::array<legboard*, 4> boards{};
  std::array<bool, 4> board_alive{{true, true, true, true}};
  std::unique_ptr<CanLegs> legs;
  std::unique_ptr<ControlCore> core;
  SimClockRpcScheduler* scheduler = nullptr;
  std::unique_ptr<sim::Simulator> sim;
  hw::JointCommands12 cmd;
  int64_t seq = 0;
  bool nan_seen = false;

  Rig() {
    can_transport_options opt;
    can_transport_options_default(&opt);
    opt.mem_hub = hub;
    for (int j = 0; j < 3; ++j) opt.filter_ids[j] = static_cast<uint32_t>(MC_ID_ABAD + j);
    opt.num_filter_ids = 3;
    std::vector<std::string> addr;
    for (int l = 0; l < 4; ++l) {
      addr.push_back("mem:can" + std::to_string(l));
      char err[256];
      EXPECT_EQ(can_transport_open(addr.back().c_str(), &opt, &board_bus[l], err, sizeof err), 0) << err;
      const legboard_params p = hw::legboard_params_for_leg(model.legs[l], l, hw::load_actuator_config(model));
      EXPECT_EQ(legboard_create(&p, board_bus[l], &boards[l], err, sizeof err), 0) << err;
    }
    legs = std::make_unique<CanLegs>(model, addr, hw::ActuatorOptions{}, hub);
    auto sched = std::make_unique<SimClockRpcScheduler>(
        control::make_rpc_solver(model, rcfg, hp, true, 1.0, /*simulated_time=*/true), rcfg.max_solve_time_s, 0.02);
    scheduler = sched.get();
    core = std::make_unique<ControlCore>(model, ccfg, rcfg, std::move(sched), CoreOptions{});
    sim = std::make_unique<sim::Simulator>(model, sim::load_scenario("config/scenarios/flat.yaml"), 1);
  }
  ~Rig() {
    legs.reset();
    for (int l = 0; l < 4; ++l) {
      legboard_destroy(boards[l]);
      can_transport_close(board_bus[l]);
    }
    can_mem_hub_destroy(hub);
  }

  void operator_says(int8_t mode, double vx, const char* gait = "trot", bool estop = false) {
    core->on_operator(command(seq++, mode, vx, gait, estop), sim->time_s(), sim->time_s());
  }

  // One controller tick and one physics step; the operator heartbeat and the controller share the sim clock.
  void step(bool corrupt_imu = false) {
    const double t = sim->time_s();
    const sim::Sensors& s = sim->sensors();
    ImuSample imu;
    imu.have = true;
    imu.accel_B = s.accel_B;
    imu.gyro_B = s.gyro_B;
    imu.quat_WB = Eigen::Quaterniond(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
    if (corrupt_imu) imu.accel_B.x() = std::nan("");
    legs->collect(t, 0.0);
    LegsInput li;
    li.joints = legs->joint_data();
    for (int l = 0; l < 4; ++l) {
      li.silent_s[l] = legs->silent_s(l, t);
      li.ever_answered[l] = legs->ever_answered(l);
    }
    core->tick(t, t, imu, 0.0, li, &cmd);
    for (int k = 0; k < 12; ++k)
      for (double v : {cmd.q_des[k], cmd.qd_des[k], cmd.kp[k], cmd.kd[k], cmd.tau_ff[k]}) nan_seen |= !std::isfinite(v);
    legs->send(cmd, t);
    double tau[12] = {0};
    for (int l = 0; l < 4; ++l) {
      if (!board_alive[l]) continue;  // a dead board: no replies, no torque
      legboard_set_shaft_state(boards[l], &s.q[3 * l], &s.qd[3 * l]);
      legboard_step(boards[l], sim->dt_s());
      legboard_joint_torque(boards[l], &tau[3 * l]);
    }
    ASSERT_EQ(sim->step(tau), sim::StepStatus::kOk);
  }
  void run_for(double seconds, bool heartbeat = true) {
    const double end = sim->time_s() + seconds;
    int k = 0;
    while (sim->time_s() < end - 1e-9) {
      if (heartbeat && k++ % 20 == 0) core->on_operator(last_, sim->time_s(), sim->time_s());
      step();
    }
  }
  void hold(int8_t mode, double vx, const char* gait = "trot", bool estop = false) {
    last_ = command(seq++, mode, vx, gait, estop);
  }
  operator_command_t last_ = command(0, operator_command_t::MODE_PASSIVE, 0.0);
};

TEST(ControlCoreClosedLoop, StandsUpOverCanAndSafetyRulesHold) {
  Rig rig;
  rig.legs->start(0.0, 0);
  rig.hold(operator_command_t::MODE_STAND_UP, 0.0, "stand");
  rig.run_for(1.5);
  rig.hold(operator_command_t::MODE_STAND, 0.0, "stand");
  rig.run_for(1.5);
  ASSERT_TRUE(rig.core->started());
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kStand);
  EXPECT_GT(rig.sim->truth().p_W.z(), 0.2) << "the robot should stand";
  // Lockstep scheduling: every plan in force was released no earlier than its request plus its solve time.
  const rpc::RpcPlan* plan = rig.core->telemetry().plan;
  const auto st = rig.core->controller().rpc().stats();
  ASSERT_NE(plan, nullptr) << "no RPC plan reached the controller: requests " << st.requests << " solves "
                           << st.solves << " failures " << st.failures;
  EXPECT_GE(st.solves, 5u);
  EXPECT_GE(rig.sim->time_s() + 1e-9, plan->t_request + plan->solve_time_s);

  // Operator silent for 0.5 s in locomotion: stop and stand (on the shared sim clock).  The standing gait
  // keeps this independent of how well the trot is tuned.
  rig.hold(operator_command_t::MODE_LOCOMOTION, 0.0, "stand");
  rig.run_for(0.3);
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kLocomotion);
  const double t_last = rig.sim->time_s();
  rig.run_for(0.45, /*heartbeat=*/false);
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kLocomotion);
  rig.run_for(0.1, false);
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kStand) << "heartbeat lost " << rig.sim->time_s() - t_last << " s ago";
  EXPECT_NE(rig.core->event().find("heartbeat lost"), std::string::npos);
  EXPECT_EQ(rig.core->operator_link().stats().heartbeat_losses, 1u);

  // A leg board goes silent: damping within 50 ms, reported; no NaN at any time.
  rig.hold(operator_command_t::MODE_STAND, 0.0, "stand");
  rig.run_for(0.2);
  rig.board_alive[1] = false;
  const double t_kill = rig.sim->time_s();
  double t_damping = -1.0;
  for (int k = 0; k < 100 && t_damping < 0.0; ++k) {
    rig.run_for(0.001);
    if (rig.core->telemetry().mode == Mode::kDamping) t_damping = rig.sim->time_s();
  }
  ASSERT_GT(t_damping, 0.0) << "no damping after a silent leg board";
  EXPECT_LE(t_damping - t_kill, 0.05);
  EXPECT_TRUE(rig.core->holds() & kHoldLegSilent);
  EXPECT_NE(rig.core->event().find("leg FL silent"), std::string::npos) << rig.core->event();
  for (int l = 0; l < 4; ++l)
    if (l != 1)
      for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(rig.cmd.kp[3 * l + j], 0.0);
        EXPECT_EQ(rig.cmd.kd[3 * l + j], rig.ccfg.damping_kd);
      }
  // Back, then an explicit stand-up resumes.
  rig.board_alive[1] = true;
  rig.run_for(0.1);
  EXPECT_EQ(rig.core->holds(), kHoldNone);
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kDamping) << "damping holds until the operator stands the robot up";
  rig.hold(operator_command_t::MODE_STAND_UP, 0.0, "stand");
  rig.run_for(0.1);
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kStandUp);

  // E-stop: damping at once.
  rig.hold(operator_command_t::MODE_LOCOMOTION, 0.0, "trot", true);
  rig.run_for(0.021);
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kDamping);

  // A non-finite IMU sample: damping, finite commands.
  rig.hold(operator_command_t::MODE_STAND_UP, 0.0, "stand");
  rig.run_for(0.05);
  rig.step(/*corrupt_imu=*/true);
  EXPECT_EQ(rig.core->telemetry().mode, Mode::kDamping);
  EXPECT_FALSE(rig.nan_seen);
  EXPECT_EQ(rig.core->nonfinite_outputs(), 0u);
  EXPECT_EQ(rig.legs->stats().refused_commands, 0u);
}

TEST(ControlCoreClosedLoop, PublishedMessagesPassValidation) {
  Rig rig;
  rig.legs->start(0.0, 0);
  rig.hold(operator_command_t::MODE_STAND_UP, 0.0, "stand");
  rig.run_for(1.2);
  rig.hold(operator_command_t::MODE_STAND, 0.0, "stand");
  rig.run_for(0.5);
  const control::LocomotionController& c = rig.core->controller();
  state_estimate_t se{};
  fill_state_estimate(c.estimate(), 123, &se);
  EXPECT_EQ(apps::message_problem(se), nullptr);
  contact_estimate_t ce{};
  fill_contact_estimate(c.estimate(), c.gait_scheduler(), rig.core->telemetry(), 123, &ce);
  EXPECT_EQ(apps::message_problem(ce), nullptr);
  ASSERT_NE(rig.core->telemetry().plan, nullptr);
  rpc_plan_t pm{};
  fill_rpc_plan(*rig.core->telemetry().plan, 100, &pm);
  EXPECT_EQ(apps::message_problem(pm), nullptr);
  EXPECT_GT(pm.n, 0);
  EXPECT_GT(pm.solve_time_ms, 0.0);
  // The encoded message decodes to the same size.
  std::vector<uint8_t> buf(pm.getEncodedSize());
  ASSERT_EQ(pm.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
}

}  // namespace
}  // namespace cheetah::ctrl_app
