// Leg-board behaviour through its CAN interface: modes, law, watchdog, replies, the firmware's handling of
// special, short and latched frames, wrapping replies, thermal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

extern "C" {
#include "legboard/can_transport.h"
#include "legboard/legboard.h"
}

namespace {

class Board : public ::testing::Test {
 protected:
  void SetUp() override { open(); }
  void TearDown() override { close(); }

  void open() {
    hub_ = can_mem_hub_create(1, 2, 256);
    ASSERT_NE(hub_, nullptr);
    can_transport_options opt;
    can_transport_options_default(&opt);
    opt.mem_hub = hub_;
    char err[256];
    ASSERT_EQ(can_transport_open("mem:leg", &opt, &board_bus_, err, sizeof err), 0) << err;
    ASSERT_EQ(can_transport_open("mem:leg", &opt, &host_, err, sizeof err), 0) << err;
    ASSERT_EQ(legboard_create(&params_, board_bus_, &board_, err, sizeof err), 0) << err;
    r_ = params_.motor[0].ranges;
  }
  void close() {
    legboard_destroy(board_);
    can_transport_close(board_bus_);
    can_transport_close(host_);
    can_mem_hub_destroy(hub_);
    board_ = nullptr;
    board_bus_ = host_ = nullptr;
    hub_ = nullptr;
  }
  void reopen(const legboard_params& p) {
    close();
    params_ = p;
    open();
  }

  void send(const mc_frame& f) {
    struct can_frame cf;
    can_frame_from_mc(&f, &cf);
    ASSERT_EQ(can_transport_send(host_, &cf), 0);
  }
  void special(uint32_t id, uint8_t code) {
    mc_frame f;
    mc_pack_special(id, code, &f);
    send(f);
  }
  void command(uint32_t id, const mc_command& c) {
    mc_frame f;
    mc_pack_command(id, &c, &r_, &f);
    send(f);
  }
  std::vector<mc_reply> replies() {
    std::vector<mc_reply> out;
    struct can_frame cf;
    while (can_transport_recv(host_, &cf, 0) == 1) {
      mc_frame f;
      can_frame_to_mc(&cf, &f);
      mc_reply rep;
      EXPECT_EQ(mc_unpack_reply(&f, &r_, &rep), 0);
      EXPECT_EQ(f.dlc, params_.reply_dlc);
      out.push_back(rep);
    }
    return out;
  }
  void shaft(double q0, double q1, double q2, double qd0 = 0, double qd1 = 0, double qd2 = 0) {
    const double q[3] = {q0, q1, q2}, qd[3] = {qd0, qd1, qd2};
    legboard_set_shaft_state(board_, q, qd);
  }
  void enter_all() {
    for (uint32_t id = 1; id <= 3; ++id) special(id, MC_SPECIAL_ENTER_MOTOR);
    ASSERT_EQ(legboard_step(board_, 0.001), 0);
    ASSERT_EQ(replies().size(), 3u);
  }
  legboard_status status() {
    legboard_status s;
    legboard_get_status(board_, &s);
    return s;
  }
  std::vector<double> torque() {
    std::vector<double> t(3);
    legboard_joint_torque(board_, t.data());
    return t;
  }

  legboard_params params_ = [] {
    legboard_params p;
    legboard_params_default(&p);
    return p;
  }();
  mc_ranges r_{};
  can_mem_hub* hub_ = nullptr;
  can_transport* board_bus_ = nullptr;
  can_transport* host_ = nullptr;
  legboard* board_ = nullptr;
};

TEST_F(Board, SpecialFramesSwitchModes) {
  EXPECT_EQ(status().mode[1], MOTOR_REST);
  special(2, MC_SPECIAL_ENTER_MOTOR);
  legboard_step(board_, 0.001);
  EXPECT_EQ(status().mode[0], MOTOR_REST);
  EXPECT_EQ(status().mode[1], MOTOR_MOTOR_MODE);
  EXPECT_EQ(replies().size(), 1u);
  special(2, MC_SPECIAL_EXIT_MOTOR);
  legboard_step(board_, 0.001);
  EXPECT_EQ(status().mode[1], MOTOR_REST);
  EXPECT_EQ(replies().size(), 1u);
}

// As the firmware: the set-zero frame's own reply carries the position sampled before it, the next reads 0.
TEST_F(Board, SetZeroAtRestOnly) {
  const double p_q = mc_quantum(r_.p_min, r_.p_max, MC_P_BITS);
  shaft(0.3, 0.0, 0.0);
  legboard_step(board_, 0.001);
  special(1, MC_SPECIAL_SET_ZERO);
  legboard_step(board_, 0.001);
  auto rep = replies();
  ASSERT_EQ(rep.size(), 1u);
  EXPECT_NEAR(rep[0].p, 0.3, p_q) << "the reply to FE: the position before zeroing";
  command(1, mc_command{0.0f, 0.0f, 0.0f, 0.0f, 0.0f});
  legboard_step(board_, 0.001);
  rep = replies();
  ASSERT_EQ(rep.size(), 1u);
  EXPECT_NEAR(rep[0].p, 0.0, p_q) << "zeroed from the next sample on";
  shaft(0.5, 0.0, 0.0);
  special(1, MC_SPECIAL_ENTER_MOTOR);
  legboard_step(board_, 0.001);
  rep = replies();
  ASSERT_EQ(rep.size(), 1u);
  EXPECT_NEAR(rep[0].p, 0.2, 2 * mc_quantum(r_.p_min, r_.p_max, MC_P_BITS));
}

// As the firmware: a command at rest is answered and latched, not applied; entering motor mode applies it
// without a new command (why the host sends a zero command before FC).
TEST_F(Board, CommandsAtRestAreLatchedAndActOnEnteringMotorMode) {
  shaft(0.0, 0.0, 0.0);
  const mc_command c{1.0f, 0.0f, 5.0f, 0.0f, 0.0f};
  command(1, c);
  legboard_step(board_, 0.001);
  EXPECT_EQ(replies().size(), 1u) << "a command at rest still gets a reply";
  EXPECT_EQ(torque()[0], 0.0);
  EXPECT_EQ(status().commands, 1u);
  const double kp_q = mc_quantum(r_.kp_min, r_.kp_max, MC_KP_BITS);
  const double p_q = mc_quantum(r_.p_min, r_.p_max, MC_P_BITS);
  enter_all();
  EXPECT_NEAR(torque()[0], 5.0, kp_q + 5.0 * p_q) << "the latched command acts on FC";
  command(1, c);
  legboard_step(board_, 0.001);
  auto rep = replies();
  ASSERT_EQ(rep.size(), 1u);
  EXPECT_NEAR(torque()[0], 5.0, kp_q + 5.0 * p_q);
  EXPECT_NEAR(rep[0].t, torque()[0], mc_quantum(r_.t_min, r_.t_max, MC_T_BITS)) << "reply carries the applied torque";
  // exit and re-enter after a zero command at rest: nothing acts
  special(1, MC_SPECIAL_EXIT_MOTOR);
  command(1, mc_command{0.0f, 0.0f, 0.0f, 0.0f, 0.0f});
  legboard_step(board_, 0.001);
  EXPECT_EQ(torque()[0], 0.0);
  EXPECT_EQ(replies().size(), 2u);
  enter_all();
  EXPECT_LE(std::fabs(torque()[0]), mc_quantum(r_.t_min, r_.t_max, MC_T_BITS));
}

TEST_F(Board, ImpedanceLawAndFeedForwardLowPass) {
  enter_all();
  shaft(0.1, 0.0, 0.0, 0.5, 0.0, 0.0);
  const mc_command c{0.3f, 1.0f, 20.0f, 0.5f, 2.0f};
  command(1, c);
  legboard_step(board_, 0.001);
  const double alpha = 0.001 / (0.001 + 1.0 / (2 * M_PI * params_.tau_ff_cutoff_hz));
  mc_command q;  // what the board decoded
  {
    mc_frame f;
    mc_pack_command(1, &c, &r_, &f);
    mc_unpack_command(&f, &r_, &q);
  }
  double ff = 0.0;
  ff += alpha * (q.t_ff - ff);
  double expect = q.kp * (q.p_des - 0.1) + q.kd * (q.v_des - 0.5) + ff;
  EXPECT_NEAR(torque()[0], expect, 1e-5);
  for (int k = 0; k < 10; ++k) {
    command(1, c);
    legboard_step(board_, 0.001);
    ff += alpha * (q.t_ff - ff);
  }
  expect = q.kp * (q.p_des - 0.1) + q.kd * (q.v_des - 0.5) + ff;
  EXPECT_NEAR(torque()[0], expect, 1e-5);
  EXPECT_NEAR(ff, q.t_ff, 1e-3) << "the low-pass settles on the command";
}

TEST_F(Board, TorqueClampsAtActuatorLimit) {
  enter_all();
  shaft(0.0, 0.0, 0.0);
  const mc_command c{10.0f, 0.0f, 500.0f, 0.0f, 0.0f};
  for (uint32_t id = 1; id <= 3; ++id) command(id, c);
  legboard_step(board_, 0.001);
  const auto t = torque();
  EXPECT_NEAR(t[0], 17.0, 1e-9);
  EXPECT_NEAR(t[1], 17.0, 1e-9);
  EXPECT_NEAR(t[2], 26.0, 1e-9) << "knee limit at the joint, through the 9.33/6 output linkage";
  auto rep = replies();
  ASSERT_EQ(rep.size(), 3u);
  EXPECT_NEAR(rep[2].t, 26.0 / (9.33 / 6.0), mc_quantum(r_.t_min, r_.t_max, MC_T_BITS));
}

// Last command at t = 0; the board ticks at 1 ms.  Zeroing must come at 25 ms +- one tick, in motor mode.
TEST_F(Board, WatchdogTripsAt25ms) {
  const double dt = 0.001;
  enter_all();
  shaft(0.0, 0.0, 0.0);
  const mc_command c{1.0f, 0.0f, 10.0f, 0.0f, 3.0f};
  command(2, c);
  legboard_step(board_, dt);
  ASSERT_GT(torque()[1], 5.0);
  int tripped_at = -1;
  for (int k = 1; k <= 40 && tripped_at < 0; ++k) {
    legboard_step(board_, dt);
    if (torque()[1] == 0.0) tripped_at = k;
  }
  ASSERT_GT(tripped_at, 0);
  EXPECT_NEAR(tripped_at * dt, 0.025, dt + 1e-9);
  EXPECT_EQ(tripped_at, 25) << "exact with a steady tick";
  EXPECT_EQ(status().watchdog_trips, 3u) << "the two motors never commanded tripped too";
  EXPECT_EQ(torque()[1], 0.0);
  EXPECT_EQ(status().mode[1], MOTOR_MOTOR_MODE);
  EXPECT_GE(tripped_at, 24);
  // a fresh command revives the motor
  command(2, c);
  legboard_step(board_, dt);
  EXPECT_GT(torque()[1], 5.0);
}

TEST_F(Board, EveryFrameGetsExactlyOneReplyAndOtherIdsAreIgnored) {
  enter_all();
  const mc_command c{0.0f, 0.0f, 1.0f, 0.1f, 0.0f};
  int sent = 0;
  for (int k = 0; k < 20; ++k) {
    for (uint32_t id = 1; id <= 3; ++id, ++sent) command(id, c);
    command(7, c);   // another bus member's id
    command(0, c);   // the master id
    if (k % 2) legboard_step(board_, 0.001); else legboard_poll(board_);
  }
  const auto rep = replies();
  ASSERT_EQ(static_cast<int>(rep.size()), sent);
  for (size_t i = 0; i < rep.size(); ++i) EXPECT_EQ(rep[i].motor_id, 1 + i % 3);
  const legboard_status s = status();
  EXPECT_EQ(s.frames_ignored, 40u);
  EXPECT_EQ(s.frames_bad, 0u);
  EXPECT_EQ(s.replies_tx, static_cast<uint64_t>(sent + 3));
}

// The firmware never checks the DLC: a short frame is a command whose missing bytes read 0 here (on the
// real controller, whatever its receive mailbox holds).  It is answered and counted.
TEST_F(Board, ShortFramesAreCommandsWithTheMissingBytesZero) {
  legboard_params p = params_;
  p.tau_ff_cutoff_hz = 0.0;  // the feed-forward acts at once
  reopen(p);
  enter_all();
  shaft(0.0, 0.0, 0.0);
  mc_frame f;
  const mc_command c{1.0f, 0.0f, 10.0f, 0.5f, 4.0f};
  mc_pack_command(1, &c, &r_, &f);
  mc_frame padded = f;
  f.dlc = 6;
  padded.data[6] = padded.data[7] = 0;  // kd's low nibble, the whole torque field
  mc_command expect;
  mc_unpack_command(&padded, &r_, &expect);
  ASSERT_NEAR(expect.t_ff, r_.t_min, 1e-6) << "a zero torque count is the bottom of the range";
  send(f);
  legboard_step(board_, 0.001);
  EXPECT_EQ(replies().size(), 1u);
  EXPECT_EQ(status().frames_bad, 1u);
  const double law = expect.kp * expect.p_des + expect.kd * expect.v_des + expect.t_ff;
  EXPECT_NEAR(torque()[0], std::clamp(law, -17.0, 17.0), 1e-5);
  // a frame of no data at all is a command too
  f.dlc = 0;
  send(f);
  legboard_step(board_, 0.001);
  EXPECT_EQ(replies().size(), 1u);
  EXPECT_NEAR(torque()[0], -17.0, 1e-9) << "p_des -12.5, kp 0, t_ff -18: clamped";
}

// Every FF x7 pattern: FC, FD, FE are the special frames; any other last byte is an ordinary command.
TEST_F(Board, SpecialFrameRoutingOfEveryFFPattern) {
  legboard_params p = params_;
  p.tau_ff_cutoff_hz = 0.0;
  reopen(p);
  shaft(0.0, 0.0, 0.0);
  enter_all();
  for (int last = 0; last < 256; ++last) {
    const uint64_t before = status().commands;
    mc_frame f;
    mc_pack_special(2, static_cast<uint8_t>(last), &f);
    send(f);
    legboard_step(board_, 0.001);
    ASSERT_EQ(replies().size(), 1u) << "pattern " << last;
    const legboard_status s = status();
    if (last == MC_SPECIAL_ENTER_MOTOR || last == MC_SPECIAL_SET_ZERO) {
      EXPECT_EQ(s.commands, before) << last;
      EXPECT_EQ(s.mode[1], MOTOR_MOTOR_MODE) << last;
    } else if (last == MC_SPECIAL_EXIT_MOTOR) {
      EXPECT_EQ(s.commands, before);
      EXPECT_EQ(s.mode[1], MOTOR_REST);
      special(2, MC_SPECIAL_ENTER_MOTOR);
      legboard_step(board_, 0.001);
      (void)replies();
    } else {
      EXPECT_EQ(s.commands, before + 1) << "pattern " << last << " is a command";
      mc_command got;
      mc_unpack_command(&f, &r_, &got);
      const double law = got.kp * got.p_des + got.kd * got.v_des + got.t_ff;
      EXPECT_NEAR(torque()[1], std::clamp(law, -17.0, 17.0), 1e-4) << last;
    }
  }
  EXPECT_EQ(status().frames_bad, 0u);
}

// Reply values beyond a range are not saturated: the firmware's packing wraps them in their bit fields.
TEST_F(Board, OutOfRangeReplyValuesWrapAsTheFirmwarePacksThem) {
  enter_all();
  shaft(0.0, 0.0, 0.0, 70.0, 0.0, 0.0);  // abad at 70 rad/s, beyond the +-65 of the v2 velocity field
  special(1, MC_SPECIAL_SET_ZERO);       // ignored in motor mode, answered
  legboard_step(board_, 0.001);
  struct can_frame cf;
  ASSERT_EQ(can_transport_recv(host_, &cf, 0), 1);
  mc_frame got;
  can_frame_to_mc(&cf, &got);
  mc_reply want{};
  want.motor_id = 1;
  want.v = 70.0f;
  want.has_headroom = 1;
  want.headroom_V = 0.0f;
  mc_frame expect;
  mc_pack_reply_unclamped(&want, &r_, params_.reply_dlc, &expect);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(got.data[i], expect.data[i]) << "byte " << i;
  mc_reply rep;
  ASSERT_EQ(mc_unpack_reply(&got, &r_, &rep), 0);
  EXPECT_LT(rep.v, 0.0f) << "wrapped to the other end, not held at +65";
  const int32_t count = mc_float_to_int_unclamped(70.0f, r_.v_min, r_.v_max, MC_V_BITS);
  EXPECT_GT(count, 4095);
  EXPECT_EQ(((got.data[3] << 4) | (got.data[4] >> 4)), count & 0xFFF);
}

// v2 firmware: every reply has 7 bytes, the last the voltage headroom over 0..40 V; v1: 6 bytes.
TEST_F(Board, SevenByteReplyCarriesHeadroom) {
  EXPECT_EQ(params_.reply_dlc, MC_REPLY_DLC_EXT) << "the default is the v2 firmware's";
  special(1, MC_SPECIAL_ENTER_MOTOR);
  legboard_step(board_, 0.001);
  struct can_frame cf;
  ASSERT_EQ(can_transport_recv(host_, &cf, 0), 1);
  ASSERT_EQ(cf.can_dlc, 7);
  const double headroom = 24.0 / std::sqrt(3.0);
  EXPECT_EQ(cf.data[6], static_cast<int>(headroom * 255.0 / 40.0)) << "40/255 V a count";
  mc_frame f;
  can_frame_to_mc(&cf, &f);
  mc_reply rep;
  ASSERT_EQ(mc_unpack_reply(&f, &r_, &rep), 0);
  EXPECT_TRUE(rep.has_headroom);
  EXPECT_NEAR(rep.headroom_V, headroom, 40.0 / 255.0);
  legboard_params p = params_;
  p.reply_dlc = mc_reply_dlc_for_firmware(MC_FIRMWARE_V1);
  reopen(p);
  special(1, MC_SPECIAL_ENTER_MOTOR);
  legboard_step(board_, 0.001);
  ASSERT_EQ(can_transport_recv(host_, &cf, 0), 1);
  EXPECT_EQ(cf.can_dlc, 6);
}

TEST_F(Board, NonFiniteShaftStateRefused) {
  enter_all();
  shaft(NAN, 0.0, 0.0);
  command(1, mc_command{1.0f, 0.0f, 10.0f, 0.0f, 0.0f});
  legboard_step(board_, 0.001);
  EXPECT_EQ(status().bad_samples, 1u);
  EXPECT_TRUE(std::isfinite(torque()[0]));
  EXPECT_NEAR(torque()[0], 10.0, 0.13) << "kp = 10 is one 12-bit count off";
}

TEST_F(Board, BadParametersRefused) {
  legboard_params p = params_;
  p.motor[1].thermal.kt_Nm_per_A = -1;
  legboard* b = nullptr;
  char err[256] = "";
  EXPECT_EQ(legboard_create(&p, board_bus_, &b, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("motor 2 KT"), std::string::npos) << err;
  p = params_;
  p.reply_dlc = 8;
  EXPECT_EQ(legboard_create(&p, board_bus_, &b, err, sizeof err), -1);
  EXPECT_EQ(b, nullptr);
}

// Held stall torque heats the winding by I^2 R: the limit derates, then the motor faults and stops.
TEST_F(Board, ThermalDeratingAndOverTemperatureFault) {
  legboard_params p = params_;
  p.motor[1].thermal.c_th_J_per_K = 2.0;  // a small thermal mass keeps the test short
  reopen(p);
  enter_all();
  shaft(0.0, 0.0, 0.0);
  const mc_command c{12.0f, 0.0f, 500.0f, 0.0f, 18.0f};
  const double dt = 0.001;
  double prev_limit = 17.0, prev_temp = 25.0;
  bool derated = false;
  int steps = 0;
  for (; steps < 60000 && status().mode[1] != MOTOR_FAULT; ++steps) {
    command(2, c);
    legboard_step(board_, dt);
    (void)replies();
    const legboard_status s = status();
    ASSERT_GE(s.winding_C[1], prev_temp - 1e-9) << "heating at stall is monotone";
    ASSERT_LE(s.torque_limit_joint_Nm[1], prev_limit + 1e-9);
    if (s.mode[1] == MOTOR_MOTOR_MODE) {
      ASSERT_NEAR(std::fabs(s.tau_joint_Nm[1]), prev_limit, 1e-6) << "held at the (derated) limit";
    }
    if (s.torque_limit_joint_Nm[1] < 16.9) derated = true;
    prev_limit = s.torque_limit_joint_Nm[1];
    prev_temp = s.winding_C[1];
  }
  const legboard_status s = status();
  std::printf("stall to fault: %.3f s at %d steps, winding %.1f C, limit %.2f N m\n", steps * dt, steps,
              s.winding_C[1], s.torque_limit_joint_Nm[1]);
  EXPECT_TRUE(derated);
  ASSERT_EQ(s.mode[1], MOTOR_FAULT);
  EXPECT_EQ(s.fault[1], LEGBOARD_FAULT_OVER_TEMP);
  EXPECT_GE(s.winding_C[1], p.motor[1].thermal.fault_C - 1e-9);
  EXPECT_EQ(torque()[1], 0.0);
  // Expected heating rate at the first tick: P = 1.5 R i^2 with i = (17 / 6) / KT, dT/dt ~ P / C.
  const double i = 17.0 / 6.0 / 0.08;
  const double rate = 1.5 * 0.105 * i * i / 2.0;
  EXPECT_GT(steps * dt, (125.0 - 25.0) / rate * 0.9) << "cannot heat faster than full torque allows";
  // The fault holds against FC and clears with FD only once the winding has cooled.
  special(2, MC_SPECIAL_ENTER_MOTOR);
  special(2, MC_SPECIAL_EXIT_MOTOR);
  legboard_step(board_, dt);
  EXPECT_EQ(status().mode[1], MOTOR_FAULT);
  for (int k = 0; k < 200000 && status().winding_C[1] >= p.motor[1].thermal.fault_clear_C; ++k) legboard_step(board_, 0.01);
  special(2, MC_SPECIAL_EXIT_MOTOR);
  legboard_step(board_, dt);
  EXPECT_EQ(status().mode[1], MOTOR_REST);
  EXPECT_EQ(status().fault[1], LEGBOARD_FAULT_NONE);
  (void)replies();
}

TEST(BoardMany, IndependentBoardsInOneProcess) {
  can_mem_hub* hub = can_mem_hub_create(4, 2, 64);
  can_transport_options opt;
  can_transport_options_default(&opt);
  opt.mem_hub = hub;
  legboard_params p;
  legboard_params_default(&p);
  can_transport* bus[4];
  can_transport* host[4];
  legboard* b[4];
  char err[256];
  for (int l = 0; l < 4; ++l) {
    const std::string a = "mem:can" + std::to_string(l);
    ASSERT_EQ(can_transport_open(a.c_str(), &opt, &bus[l], err, sizeof err), 0) << err;
    ASSERT_EQ(can_transport_open(a.c_str(), &opt, &host[l], err, sizeof err), 0) << err;
    p.leg = l;
    ASSERT_EQ(legboard_create(&p, bus[l], &b[l], err, sizeof err), 0) << err;
  }
  mc_frame f;
  struct can_frame cf;
  mc_pack_special(1, MC_SPECIAL_ENTER_MOTOR, &f);
  can_frame_from_mc(&f, &cf);
  can_transport_send(host[2], &cf);
  for (int l = 0; l < 4; ++l) legboard_step(b[l], 0.001);
  for (int l = 0; l < 4; ++l) {
    legboard_status s;
    legboard_get_status(b[l], &s);
    EXPECT_EQ(s.mode[0], l == 2 ? MOTOR_MOTOR_MODE : MOTOR_REST);
    EXPECT_EQ(s.leg, l);
    legboard_destroy(b[l]);
    can_transport_close(bus[l]);
    can_transport_close(host[l]);
  }
  can_mem_hub_destroy(hub);
}

}  // namespace
