// Host side: joint <-> frame conversion through a real board, per-motor reply timeouts and stale data,
// and the in-process actuator path against the ideal actuators on a closed loop.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/hw_bridge/actuator_path.h"
#include "apps/hw_bridge/leg_can_driver.h"
#include "model/robot_model.h"

extern "C" {
#include "legboard/legboard.h"
}

namespace {

using cheetah::hw::LegCanDriver;
using cheetah::hw::LegCommand;

struct Bus {
  Bus() {
    hub = can_mem_hub_create(1, 2, 64);
    can_transport_options o;
    can_transport_options_default(&o);
    o.mem_hub = hub;
    char err[256];
    can_transport_options board_o = o;
    for (int j = 0; j < 3; ++j) board_o.filter_ids[j] = 1 + j;
    board_o.num_filter_ids = 3;
    EXPECT_EQ(can_transport_open("mem:b", &board_o, &board_side, err, sizeof err), 0) << err;
    o.filter_ids[0] = 0;
    o.num_filter_ids = 1;
    EXPECT_EQ(can_transport_open("mem:b", &o, &host_side, err, sizeof err), 0) << err;
  }
  ~Bus() {
    can_transport_close(board_side);
    can_transport_close(host_side);
    can_mem_hub_destroy(hub);
  }
  can_mem_hub* hub = nullptr;
  can_transport* board_side = nullptr;
  can_transport* host_side = nullptr;
};

TEST(LegCanDriver, CommandsAndRepliesThroughABoard) {
  Bus bus;
  legboard_params p;
  legboard_params_default(&p);
  legboard* board = nullptr;
  char err[256];
  ASSERT_EQ(legboard_create(&p, bus.board_side, &board, err, sizeof err), 0) << err;
  LegCanDriver host(bus.host_side, cheetah::hw::LegCanConfig{});
  EXPECT_FALSE(host.enter_motor_mode(0.0, 0)) << "no answer before the board ran";
  legboard_poll(board);
  host.receive(0.0, 0);
  EXPECT_TRUE(host.feedback().valid);
  const double q[3] = {0.1, -0.8, 1.6}, qd[3] = {0.5, -1.0, 2.0};
  legboard_set_shaft_state(board, q, qd);
  LegCommand cmd;
  cmd[0] = {0.2, 0.0, 20.0, 0.5, 1.0};
  cmd[1] = {-0.7, 0.0, 20.0, 0.5, -2.0};
  cmd[2] = {1.5, 0.0, 20.0, 0.5, 3.0};
  double t = 0.0;
  for (int k = 0; k < 20; ++k, t += 0.001) {  // the feed-forward filter settles
    ASSERT_TRUE(host.send_command(cmd, t));
    legboard_step(board, 0.001);
    EXPECT_EQ(host.receive(t, 0), 3);
  }
  const auto& fb = host.feedback();
  ASSERT_TRUE(fb.valid);
  double tau_board[3];
  legboard_joint_torque(board, tau_board);
  for (int j = 0; j < 3; ++j) {
    const mc_ranges& r = host.ranges(j);
    const double ratio = host.config().output_ratio[j];
    EXPECT_NEAR(fb.motor[j].q, q[j], mc_quantum(r.p_min, r.p_max, MC_P_BITS) / ratio * 1.01);
    EXPECT_NEAR(fb.motor[j].qd, qd[j], mc_quantum(r.v_min, r.v_max, MC_V_BITS) / ratio * 1.01);
    EXPECT_NEAR(fb.motor[j].tau, tau_board[j], mc_quantum(r.t_min, r.t_max, MC_T_BITS) * ratio * 1.01);
    // the board applied the joint-side law (within the command quantization)
    const double expect = cmd[j].kp * (cmd[j].q_des - q[j]) + cmd[j].kd * (cmd[j].qd_des - qd[j]) + cmd[j].tau_ff;
    EXPECT_NEAR(tau_board[j], expect, 0.08) << "joint " << j;
    EXPECT_EQ(fb.motor[j].timeouts, 0u);
  }
  EXPECT_TRUE(host.exit_motor_mode(t, 0) == false);  // answers come with the next board poll
  legboard_poll(board);
  host.receive(t, 0);
  legboard_status s;
  legboard_get_status(board, &s);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(s.mode[j], MOTOR_REST);
  LegCommand bad = cmd;
  bad[1].kp = NAN;
  EXPECT_FALSE(host.send_command(bad, t));
  legboard_destroy(board);
}

// A motor that never answers times out after reply_timeout_s; its data turn stale after stale_after_s.
TEST(LegCanDriver, SilentMotorTimesOutAndGoesStale) {
  Bus bus;
  cheetah::hw::LegCanConfig cfg;
  cfg.reply_timeout_s = 0.002;
  cfg.stale_after_s = 0.010;
  LegCanDriver host(bus.host_side, cfg);
  const mc_ranges r = cfg.ranges[0];
  // a responder standing in for motors 1 and 2 only
  auto answer = [&](double) {
    struct can_frame cf;
    while (can_transport_recv(bus.board_side, &cf, 0) == 1) {
      if (cf.can_id == 3) continue;
      mc_reply rep{};
      rep.motor_id = static_cast<uint8_t>(cf.can_id);
      rep.p = 0.25f;
      mc_frame f;
      mc_pack_reply(&rep, &r, MC_REPLY_DLC, &f);
      struct can_frame out;
      can_frame_from_mc(&f, &out);
      can_transport_send(bus.board_side, &out);
    }
  };
  LegCommand cmd{};
  double t = 0.0;
  for (int k = 0; k < 5; ++k, t += 0.001) {
    host.send_command(cmd, t);
    answer(t);
    host.receive(t, 0);
    host.update_status(t + 0.0025);  // past the reply timeout, before the next command
  }
  const auto& fb = host.feedback();
  EXPECT_FALSE(fb.valid);
  EXPECT_EQ(fb.motor[0].timeouts, 0u);
  EXPECT_EQ(fb.motor[1].timeouts, 0u);
  EXPECT_EQ(fb.motor[2].timeouts, 5u);
  EXPECT_TRUE(fb.motor[2].timed_out);
  EXPECT_TRUE(fb.motor[2].stale) << "never answered";
  EXPECT_FALSE(fb.motor[0].stale);
  EXPECT_NEAR(fb.motor[0].q, 0.25, 1e-3);
  // everyone goes quiet: motors 1 and 2 turn stale once their last reply is older than stale_after_s
  host.update_status(t + 0.009);
  EXPECT_FALSE(host.feedback().motor[0].stale);
  host.update_status(t + 0.0111);
  EXPECT_TRUE(host.feedback().motor[0].stale);
  EXPECT_TRUE(host.feedback().motor[1].stale);
}

// The same closed loop (a 1-DOF inertia per joint) through the leg-board path and through the ideal
// actuators: both settle on the target, and the board path's joint data match the shaft state.
TEST(ActuatorPath, ClosedLoopMatchesIdealActuators) {
  const cheetah::RobotModel model = cheetah::load_robot_model("config/robots/mini_cheetah.yaml");
  double final_err[2] = {0, 0};
  for (int ideal = 0; ideal < 2; ++ideal) {
    cheetah::hw::ActuatorPathOptions opt;
    opt.ideal = ideal;
    cheetah::hw::ActuatorPath path(model, opt);
    std::array<double, 12> q{}, qd{}, tau{};
    for (int i = 0; i < 12; ++i) q[i] = model.legs[i / 3].q_stand[i % 3];
    const double inertia = 0.02, dt = 0.001;
    path.start(0.0);
    path.actuate(q, qd, dt, &tau);  // the boards answer the mode change
    cheetah::hw::JointCommands12 cmd;
    for (int i = 0; i < 12; ++i) {
      cmd.q_des[i] = q[i] + 0.3 * ((i % 2) ? 1 : -1);
      cmd.kp[i] = 30.0;
      cmd.kd[i] = 1.0;
    }
    for (int k = 0; k < 1500; ++k) {
      ASSERT_TRUE(path.command(cmd, k * dt));
      path.actuate(q, qd, dt, &tau);
      for (int i = 0; i < 12; ++i) {
        ASSERT_TRUE(std::isfinite(tau[i]));
        qd[i] += tau[i] / inertia * dt;
        q[i] += qd[i] * dt;
      }
      if (k > 2) {
        const auto& d = path.joint_data();
        for (int l = 0; l < 4; ++l) ASSERT_TRUE(d.valid[l]) << "leg " << l << " tick " << k;
      }
    }
    const auto& d = path.joint_data();
    double err = 0;
    for (int i = 0; i < 12; ++i) {
      err = std::max(err, std::fabs(q[i] - cmd.q_des[i]));
      EXPECT_NEAR(d.q[i], q[i], 0.02) << "reply one tick old, quantized";
    }
    final_err[ideal] = err;
    if (!ideal) {
      const legboard_status s = path.board_status(1);
      EXPECT_EQ(s.frames_bad, 0u);
      EXPECT_EQ(s.watchdog_trips, 0u);
      EXPECT_EQ(path.host_feedback(1).motor[2].timeouts, 0u);
      cheetah::hw::JointCommands12 bad = cmd;
      bad.tau_ff[4] = NAN;
      EXPECT_FALSE(path.command(bad, 2.0));
    }
  }
  EXPECT_LT(final_err[0], 0.01);
  EXPECT_LT(final_err[1], 0.01);
}

// The leg-board path quantizes exactly like the frames: a feed-forward torque reaches the simulator as the
// 12-bit value the motor unpacked (after the feed-forward filter settled), and the controller sees the
// shaft state as the 16/12-bit reply fields.  The ideal path passes both through unquantized.
TEST(ActuatorPath, BoardPathQuantizesLikeTheFrames) {
  const cheetah::RobotModel model = cheetah::load_robot_model("config/robots/mini_cheetah.yaml");
  mc_ranges r;
  mc_ranges_for_firmware(MC_FIRMWARE_V2, &r);
  const auto quant = [](double x, float lo, float hi, int bits) {
    return static_cast<double>(mc_uint_to_float(mc_float_to_uint(static_cast<float>(x), lo, hi, bits), lo, hi, bits));
  };
  for (int ideal = 0; ideal < 2; ++ideal) {
    cheetah::hw::ActuatorPathOptions opt;
    opt.ideal = ideal;
    cheetah::hw::ActuatorPath path(model, opt);
    std::array<double, 12> q{}, qd{}, tau{};
    cheetah::hw::JointCommands12 cmd;
    for (int i = 0; i < 12; ++i) {
      q[i] = 0.1234567 * (i + 1) - 0.7;
      qd[i] = 0.37 * (i % 5) - 0.9;
      cmd.tau_ff[i] = 1.2345678 * ((i % 2) ? 1 : -1) + 0.01 * i;  // off the 12-bit grid
    }
    path.start(0.0);
    for (int k = 0; k < 80; ++k) {  // the feed-forward filter settles
      ASSERT_TRUE(path.command(cmd, k * 0.001));
      path.actuate(q, qd, 0.001, &tau);
    }
    const auto& d = path.joint_data();
    for (int i = 0; i < 12; ++i) {
      const double ratio = model.legs[i / 3].gear_ratio[i % 3] / model.legs[i / 3].gear_ratio[0];
      if (ideal) {
        EXPECT_EQ(tau[i], cmd.tau_ff[i]);
        EXPECT_EQ(d.q[i], q[i]);
        continue;
      }
      const double tau_frame = quant(cmd.tau_ff[i] / ratio, r.t_min, r.t_max, MC_T_BITS);
      EXPECT_NEAR(tau[i], tau_frame * ratio, 1e-9) << "joint " << i;
      EXPECT_GT(std::fabs(tau[i] - cmd.tau_ff[i]), 1e-6) << "quantization is in the loop, joint " << i;
      EXPECT_LE(std::fabs(tau[i] - cmd.tau_ff[i]), mc_quantum(r.t_min, r.t_max, MC_T_BITS) * ratio * 1.001);
      EXPECT_DOUBLE_EQ(d.q[i], quant(q[i] * ratio, r.p_min, r.p_max, MC_P_BITS) / ratio) << "joint " << i;
      EXPECT_DOUBLE_EQ(d.qd[i], quant(qd[i] * ratio, r.v_min, r.v_max, MC_V_BITS) / ratio) << "joint " << i;
      EXPECT_DOUBLE_EQ(d.tau[i], quant(tau[i] / ratio, r.t_min, r.t_max, MC_T_BITS) * ratio) << "joint " << i;
    }
    if (!ideal) {
      for (int l = 0; l < 4; ++l) {
        const legboard_status s = path.board_status(l);
        EXPECT_EQ(s.commands, 80u * 3 + 3) << "three command frames per leg per tick, and the zero command before FC";
        EXPECT_EQ(s.replies_tx, 80u * 3 + 6) << "one reply each, and one per zero-command and enter-motor-mode frame";
        for (int j = 0; j < 3; ++j) EXPECT_EQ(s.mode[j], MOTOR_MOTOR_MODE);
      }
      path.stop(0.08);
      for (int l = 0; l < 4; ++l) {
        const legboard_status s = path.board_status(l);
        for (int j = 0; j < 3; ++j) EXPECT_EQ(s.mode[j], MOTOR_REST) << "stop() leaves motor mode";
      }
    }
  }
}

}  // namespace
