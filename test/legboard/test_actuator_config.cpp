// The actuator file and what the host side and the leg boards make of it: the shipped file is the
// compiled-in behaviour, bad values and unknown keys are refused with file, line and key, per-motor
// ranges (a +-40 N m torque range) round-trip, signs / offsets / gain conventions, the firmware's
// torque limit as an option, and cheetah-can-check naming a motor's wrong torque range.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <unistd.h>

#include "apps/hw_bridge/actuator_config.h"
#include "apps/hw_bridge/can_check.h"
#include "apps/hw_bridge/leg_can_driver.h"
#include "model/robot_model.h"

extern "C" {
#include "legboard/legboard.h"
}

namespace {

using namespace cheetah;
using namespace cheetah::hw;

const RobotModel& model() {
  static const RobotModel m = load_robot_model("config/robots/mini_cheetah.yaml");
  return m;
}

std::string parse_error(const std::string& yaml) {
  try {
    parse_actuator_config(yaml, "act.yaml", model());
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(ActuatorConfig, ShippedFileIsTheCompiledInBehaviour) {
  ASSERT_FALSE(model().actuator_file.empty());
  const ActuatorConfig c = load_actuator_config(model());
  const ActuatorConfig d;
  EXPECT_EQ(c.firmware, MC_FIRMWARE_V2);
  EXPECT_EQ(c.reply_dlc, 7);
  EXPECT_EQ(c.gains, GainConvention::kJoint);
  EXPECT_EQ(c.board_torque_limit, BoardTorqueLimit::kJointLimits);
  EXPECT_EQ(c.tau_ff_cutoff_hz, d.tau_ff_cutoff_hz);
  EXPECT_EQ(c.watchdog_timeout_s, d.watchdog_timeout_s);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(c.motor[j].t_max_Nm(), 18.0, 1e-9) << "I_MAX KT GR";
    mc_ranges published;
    mc_ranges_for_firmware(MC_FIRMWARE_V2, &published);
    const mc_ranges r = c.motor[j].ranges();
    EXPECT_EQ(r.p_max, published.p_max);
    EXPECT_EQ(r.v_max, published.v_max);
    EXPECT_EQ(r.kp_max, published.kp_max);
    EXPECT_EQ(r.kd_max, published.kd_max);
    EXPECT_NEAR(r.t_max, published.t_max, 1e-5);
  }
  for (int l = 0; l < 4; ++l) {
    const legboard_params p = legboard_params_for_leg(model().legs[l], l, c);
    std::string why;
    EXPECT_TRUE(motor_protocol_carries(model().legs[l], l, c, &why)) << why;
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(p.motor[j].tau_max_joint_Nm, model().legs[l].tau_max[j]);
      EXPECT_NEAR(p.motor[j].output_ratio, j == 2 ? 9.33 / 6.0 : 1.0, 1e-12);
      EXPECT_EQ(p.motor[j].sign, 1.0);
      EXPECT_EQ(p.motor[j].zero_offset_rad, 0.0);
    }
  }
}

TEST(ActuatorConfig, BadValuesAndUnknownKeysAreRefusedWithTheirKey) {
  EXPECT_NE(parse_error("motors: {knee: {i_maks: 40}}").find("key 'motors.knee.i_maks': unknown key"), std::string::npos)
      << parse_error("motors: {knee: {i_maks: 40}}");
  EXPECT_NE(parse_error("firmware: v3").find("key 'firmware': expected v1 or v2"), std::string::npos);
  EXPECT_NE(parse_error("gain_convention: mit").find("expected joint or motor"), std::string::npos);
  EXPECT_NE(parse_error("mounting: {FR: {sign: [1, 0.5, 1]}}").find("key 'mounting.FR.sign': expected 1 or -1"),
            std::string::npos)
      << parse_error("mounting: {FR: {sign: [1, 0.5, 1]}}");
  EXPECT_NE(parse_error("mounting: {XX: {}}").find("unknown key"), std::string::npos);
  EXPECT_NE(parse_error("emulator: {torque_limit: firmware}").find("expected joint_limits or current_limit"),
            std::string::npos);
  EXPECT_NE(parse_error("motors: {hip: {kt: -1}}").find("key 'motors.hip.kt'"), std::string::npos);
  EXPECT_NE(parse_error("motors: {hip: {kt: .nan}}").find("key 'motors.hip.kt'"), std::string::npos);
  EXPECT_EQ(parse_error("{}"), "") << "every key is optional";
}

TEST(ActuatorConfig, FirmwareGenerationSetsTheVelocityRangeTheFileLeavesOpenAndTheReplyLength) {
  ActuatorOptions v1;
  v1.firmware = MC_FIRMWARE_V1;
  const ActuatorConfig a = parse_actuator_config("motors: {knee: {v_max: 30}}", "act.yaml", model(), v1);
  EXPECT_EQ(a.motor[0].v_max_rad_s, 45.0);
  EXPECT_EQ(a.motor[2].v_max_rad_s, 30.0) << "set in the file";
  EXPECT_EQ(a.reply_dlc, 6);
  const ActuatorConfig b = parse_actuator_config("firmware: v1", "act.yaml", model());
  EXPECT_EQ(b.motor[1].v_max_rad_s, 45.0);
  ActuatorOptions dlc7;
  dlc7.reply_dlc = 7;
  EXPECT_EQ(parse_actuator_config("firmware: v1", "act.yaml", model(), dlc7).reply_dlc, 7);
  std::string why;
  const ActuatorConfig c = parse_actuator_config("motors: {knee: {v_max: 30}}", "act.yaml", model());
  EXPECT_FALSE(motor_protocol_carries(model().legs[0], 0, c, &why)) << "26 rad/s x 1.555 is beyond 30";
  EXPECT_NE(why.find("velocity field"), std::string::npos) << why;
  const ActuatorConfig d = parse_actuator_config("mounting: {BL: {zero_offset: [0, 10, 0]}}", "act.yaml", model());
  EXPECT_TRUE(motor_protocol_carries(model().legs[0], 0, d, &why));
  EXPECT_FALSE(motor_protocol_carries(model().legs[3], 3, d, &why)) << "hip at 3.5 rad + 10 is beyond 12.5";
  EXPECT_NE(why.find("position field"), std::string::npos) << why;
}

TEST(ActuatorConfig, FirmwareCurrentLimitIsAnOption) {
  const ActuatorConfig c = parse_actuator_config("emulator: {torque_limit: current_limit}", "act.yaml", model());
  const legboard_params p = legboard_params_for_leg(model().legs[1], 1, c);
  EXPECT_NEAR(p.motor[0].tau_max_joint_Nm, 18.0, 1e-9);
  EXPECT_NEAR(p.motor[1].tau_max_joint_Nm, 18.0, 1e-9);
  EXPECT_NEAR(p.motor[2].tau_max_joint_Nm, 18.0 * 9.33 / 6.0, 1e-9) << "18 N m at the actuator, 28 at the knee";
}

// A board and its host over an in-memory bus, both made from one actuator configuration.
struct Leg {
  Leg(const ActuatorConfig& cfg, int leg_index) {
    hub = can_mem_hub_create(1, 2, 64);
    can_transport_options o;
    can_transport_options_default(&o);
    o.mem_hub = hub;
    char err[256];
    EXPECT_EQ(can_transport_open("mem:b", &o, &board_side, err, sizeof err), 0) << err;
    EXPECT_EQ(can_transport_open("mem:b", &o, &host_side, err, sizeof err), 0) << err;
    legboard_params p = legboard_params_for_leg(model().legs[leg_index], leg_index, cfg);
    p.tau_ff_cutoff_hz = 0.0;
    EXPECT_EQ(legboard_create(&p, board_side, &board, err, sizeof err), 0) << err;
    host = std::make_unique<LegCanDriver>(host_side, leg_can_config_for_leg(model().legs[leg_index], leg_index, cfg));
    host->enter_motor_mode(0.0, 0);
    legboard_step(board, 0.001);
    host->receive(0.0, 0);
  }
  ~Leg() {
    host.reset();
    legboard_destroy(board);
    can_transport_close(board_side);
    can_transport_close(host_side);
    can_mem_hub_destroy(hub);
  }
  void tick(const LegCommand& cmd, const double q[3], const double qd[3]) {
    legboard_set_shaft_state(board, q, qd);
    host->send_command(cmd, t);
    legboard_step(board, 0.001);
    host->receive(t, 0);
    t += 0.001;
  }
  can_mem_hub* hub = nullptr;
  can_transport *board_side = nullptr, *host_side = nullptr;
  legboard* board = nullptr;
  std::unique_ptr<LegCanDriver> host;
  double t = 0.001;
};

// I_MAX KT GR = 40 N m: host and board agree on the torque field, which round-trips within one quantum.
TEST(ActuatorConfig, FortyNewtonMetreTorqueRangeRoundTripsWithinAQuantum) {
  const std::string yaml = "motors: {abad: {i_max: 83.3333333}, hip: {i_max: 83.3333333}, knee: {i_max: 83.3333333}}\n"
                           "emulator: {torque_limit: current_limit}\n";
  const ActuatorConfig c = parse_actuator_config(yaml, "act.yaml", model());
  ASSERT_NEAR(c.motor[2].t_max_Nm(), 40.0, 1e-5);
  Leg leg(c, 0);
  const double q[3] = {0, 0, 0}, qd[3] = {0, 0, 0};
  const double quantum = 80.0 / 4095.0;
  for (double tau : {-39.9, -25.0, -0.3, 0.0, 7.77, 33.3, 39.99}) {
    LegCommand cmd{};
    for (int j = 0; j < 3; ++j) cmd[j].tau_ff = tau * leg.host->config().output_ratio[j];
    leg.tick(cmd, q, qd);
    leg.tick(cmd, q, qd);
    double applied[3];
    legboard_joint_torque(leg.board, applied);
    for (int j = 0; j < 3; ++j) {
      const double r = leg.host->config().output_ratio[j];
      EXPECT_NEAR(applied[j] / r, tau, quantum * 1.001) << "the motor got the torque, joint " << j;
      EXPECT_NEAR(leg.host->feedback().motor[j].tau / r, applied[j] / r, quantum * 1.001) << "and the reply carries it";
    }
  }
}

// Sign -1 and zero offsets on both ends: the joint sees its own state and gets its own law; the frames
// carry the motor's side.  The gain convention scales only kp and kd.
TEST(ActuatorConfig, SignsZeroOffsetsAndGainConventions) {
  const std::string mount = "mounting: {FL: {sign: [-1, 1, -1], zero_offset: [0.0, -1.5708, 4.35]}}\n";
  for (const char* gains : {"joint", "motor"}) {
    const ActuatorConfig c = parse_actuator_config(mount + "gain_convention: " + gains + "\n", "act.yaml", model());
    Leg leg(c, 1);
    const LegCanDriver& h = *leg.host;
    const double r = 9.33 / 6.0;
    const JointCommand jc{1.2, 0.5, 30.0, 0.8, 2.0};
    const mc_command m = h.to_frame(2, jc);
    EXPECT_NEAR(m.p_des, -r * 1.2 + 4.35, 1e-5);
    EXPECT_NEAR(m.v_des, -r * 0.5, 1e-5);
    EXPECT_NEAR(m.t_ff, -2.0 / r, 1e-5);
    const double gain_scale = std::string(gains) == "joint" ? 1.0 / (r * r) : 1.0;
    EXPECT_NEAR(m.kp, 30.0 * gain_scale, 1e-4);
    EXPECT_NEAR(m.kd, 0.8 * gain_scale, 1e-6);
    const mc_command hip = h.to_frame(1, jc);
    EXPECT_NEAR(hip.p_des, 1.2 - 1.5708, 1e-5);
    // closed loop: shaft state back as the joint's, torque at the joint as the law asks
    const double q[3] = {0.1, -0.8, 1.6}, qd[3] = {0.3, -0.2, 0.4};
    LegCommand cmd;
    cmd[0] = {0.2, 0.0, 20.0, 0.5, 1.0};
    cmd[1] = {-0.7, 0.0, 20.0, 0.5, -2.0};
    cmd[2] = {1.5, 0.0, 20.0, 0.5, 3.0};
    leg.tick(cmd, q, qd);
    leg.tick(cmd, q, qd);
    double tau[3];
    legboard_joint_torque(leg.board, tau);
    for (int j = 0; j < 3; ++j) {
      const double rj = h.config().output_ratio[j];
      const mc_ranges& rr = h.ranges(j);
      EXPECT_NEAR(h.feedback().motor[j].q, q[j], mc_quantum(rr.p_min, rr.p_max, MC_P_BITS) / rj * 1.01) << j;
      EXPECT_NEAR(h.feedback().motor[j].qd, qd[j], mc_quantum(rr.v_min, rr.v_max, MC_V_BITS) / rj * 1.01) << j;
      const double k = (std::string(gains) == "joint" || j < 2) ? 1.0 : rj * rj;  // kMotor: the knee gets r^2 x
      const double law = k * (cmd[j].kp * (cmd[j].q_des - q[j]) + cmd[j].kd * (cmd[j].qd_des - qd[j])) + cmd[j].tau_ff;
      EXPECT_NEAR(tau[j], law, 0.1) << gains << " joint " << j;
      EXPECT_NEAR(h.feedback().motor[j].tau, tau[j], mc_quantum(rr.t_min, rr.t_max, MC_T_BITS) * rj * 1.01);
    }
  }
}

// cheetah-can-check against a board in a thread on a private UDP bus: it passes with the board's own
// configuration, and against a motor whose torque range is +-40 N m (I_MAX KT GR) it fails and names it.
// With `gentle_Nm` > 0 the shafts move: each joint is an inertia with damping driven by the board's torque
// (a leg in the air, without gravity), and the check runs gently.
std::string run_check_against(const ActuatorConfig& board_cfg, const ActuatorConfig& check_cfg, int port, int* failed,
                              double gentle_Nm = 0.0) {
  const std::string addr = "udp:check@" + std::to_string(port);
  can_transport_options bo;
  can_transport_options_default(&bo);
  for (int j = 0; j < 3; ++j) bo.filter_ids[j] = 1 + j;
  bo.num_filter_ids = 3;
  can_transport_options ho;
  can_transport_options_default(&ho);
  ho.filter_ids[0] = 0;
  ho.num_filter_ids = 1;
  can_transport *board_bus = nullptr, *host_bus = nullptr;
  char err[256];
  EXPECT_EQ(can_transport_open(addr.c_str(), &bo, &board_bus, err, sizeof err), 0) << err;
  EXPECT_EQ(can_transport_open(addr.c_str(), &ho, &host_bus, err, sizeof err), 0) << err;
  const legboard_params p = legboard_params_for_leg(model().legs[0], 0, board_cfg);
  legboard* board = nullptr;
  EXPECT_EQ(legboard_create(&p, board_bus, &board, err, sizeof err), 0) << err;
  std::atomic<bool> stop{false};
  std::thread ticker([&] {
    double q[3] = {0.1, -0.8, 1.6}, qd[3] = {0, 0, 0}, tau[3];
    while (!stop) {
      legboard_set_shaft_state(board, q, qd);
      legboard_step(board, 0.001);
      if (gentle_Nm > 0.0) {
        legboard_joint_torque(board, tau);
        for (int j = 0; j < 3; ++j) {
          qd[j] += 0.001 * (tau[j] - 0.3 * qd[j]) / 0.02;  // J = 0.02 kg m^2, b = 0.3 N m s/rad
          q[j] += 0.001 * qd[j];
        }
      }
      usleep(1000);
    }
  });
  CanCheckOptions opt;
  const legboard_params q = legboard_params_for_leg(model().legs[0], 0, check_cfg);
  opt.reply_dlc = check_cfg.reply_dlc;
  opt.sweep_per_motor = gentle_Nm > 0.0 ? 6 : 4;
  opt.gentle_torque_Nm = gentle_Nm;
  for (int j = 0; j < 3; ++j) {
    opt.ranges[j] = q.motor[j].ranges;
    opt.torque_limit_frame[j] = q.motor[j].tau_max_joint_Nm / q.motor[j].output_ratio;
  }
  char* text = nullptr;
  size_t len = 0;
  std::FILE* out = open_memstream(&text, &len);
  *failed = run_can_check(host_bus, opt, out);
  std::fclose(out);
  const std::string report(text, len);
  std::free(text);
  stop = true;
  ticker.join();
  legboard_destroy(board);
  can_transport_close(board_bus);
  can_transport_close(host_bus);
  return report;
}

TEST(CanCheck, PassesOnTheEmulatorAndNamesAWrongTorqueRange) {
  const ActuatorConfig shipped = load_actuator_config(model());
  int failed = -1;
  std::string report = run_check_against(shipped, shipped, 17961, &failed);
  EXPECT_EQ(failed, 0) << report;
  const ActuatorConfig forty = parse_actuator_config(
      "motors: {abad: {i_max: 83.3333333}, hip: {i_max: 83.3333333}, knee: {i_max: 83.3333333}}\n", "act.yaml", model());
  report = run_check_against(forty, shipped, 17962, &failed);
  EXPECT_GT(failed, 0) << report;
  EXPECT_NE(report.find("FAIL command_sweep"), std::string::npos) << report;
  const size_t at = report.find("torque range looks like +-");
  ASSERT_NE(at, std::string::npos) << report;
  EXPECT_NEAR(std::stod(report.substr(at + 26)), 40.0, 0.4) << report;
  std::printf("%s", report.c_str());
}

// The gentle check (legs in the air): passes on shafts that move under its commands, and still names a
// wrong torque range.
TEST(CanCheck, GentleCheckPassesOnMovingShaftsAndNamesAWrongTorqueRange) {
  const ActuatorConfig shipped = load_actuator_config(model());
  int failed = -1;
  std::string report = run_check_against(shipped, shipped, 17963, &failed, 2.0);
  EXPECT_EQ(failed, 0) << report;
  const ActuatorConfig forty = parse_actuator_config(
      "motors: {abad: {i_max: 83.3333333}, hip: {i_max: 83.3333333}, knee: {i_max: 83.3333333}}\n", "act.yaml", model());
  report = run_check_against(forty, shipped, 17964, &failed, 2.0);
  EXPECT_GT(failed, 0) << report;
  const size_t at = report.find("torque range looks like +-");
  ASSERT_NE(at, std::string::npos) << report;
  EXPECT_NEAR(std::stod(report.substr(at + 26)), 40.0, 2.0) << report;
  std::printf("%s", report.c_str());
}

}  // namespace
