// Protocol fields: round trips within one quantum over the whole range, clamping, special frames, layout.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

extern "C" {
#include "legboard/mc_protocol.h"
}

namespace {

mc_ranges ranges(mc_firmware fw) {
  mc_ranges r;
  EXPECT_EQ(mc_ranges_for_firmware(fw, &r), 0);
  return r;
}

struct Field {
  const char* name;
  float mc_command::*member;
  float mc_ranges::*min;
  float mc_ranges::*max;
  int bits;
};

const Field kFields[] = {
    {"p_des", &mc_command::p_des, &mc_ranges::p_min, &mc_ranges::p_max, MC_P_BITS},
    {"v_des", &mc_command::v_des, &mc_ranges::v_min, &mc_ranges::v_max, MC_V_BITS},
    {"kp", &mc_command::kp, &mc_ranges::kp_min, &mc_ranges::kp_max, MC_KP_BITS},
    {"kd", &mc_command::kd, &mc_ranges::kd_min, &mc_ranges::kd_max, MC_KD_BITS},
    {"t_ff", &mc_command::t_ff, &mc_ranges::t_min, &mc_ranges::t_max, MC_T_BITS},
};

TEST(McProtocol, FirmwareRanges) {
  EXPECT_FLOAT_EQ(ranges(MC_FIRMWARE_V1).v_max, 45.0f);
  EXPECT_FLOAT_EQ(ranges(MC_FIRMWARE_V2).v_max, 65.0f);
  const mc_ranges r = ranges(MC_FIRMWARE_V2);
  EXPECT_FLOAT_EQ(r.p_max, 12.5f);
  EXPECT_FLOAT_EQ(r.kp_max, 500.0f);
  EXPECT_FLOAT_EQ(r.kd_max, 5.0f);
  EXPECT_FLOAT_EQ(r.t_max, 18.0f);
  mc_firmware fw;
  EXPECT_EQ(mc_firmware_parse("v1", &fw), 0);
  EXPECT_EQ(fw, MC_FIRMWARE_V1);
  EXPECT_EQ(mc_firmware_parse("v3", &fw), -1);
}

// Every command field, swept over its range (and for both generations), comes back within one quantum.
TEST(McProtocol, CommandFieldsRoundTripWithinOneQuantum) {
  for (mc_firmware fw : {MC_FIRMWARE_V1, MC_FIRMWARE_V2}) {
    const mc_ranges r = ranges(fw);
    for (const Field& fd : kFields) {
      const float lo = r.*fd.min, hi = r.*fd.max;
      const float q = mc_quantum(lo, hi, fd.bits);
      const int n = 5000;
      for (int i = 0; i <= n; ++i) {
        mc_command c{1.0f, -2.0f, 10.0f, 0.5f, 1.0f};
        const float x = lo + (hi - lo) * static_cast<float>(i) / n;
        c.*fd.member = x;
        mc_frame f;
        mc_pack_command(2, &c, &r, &f);
        ASSERT_EQ(f.dlc, MC_COMMAND_DLC);
        ASSERT_EQ(f.id, 2u);
        mc_command back;
        ASSERT_EQ(mc_unpack_command(&f, &r, &back), 0);
        ASSERT_LE(std::fabs(back.*fd.member - x), q * 1.001f) << fd.name << " x=" << x;
        ASSERT_LE(back.*fd.member, x + 1e-4f) << fd.name << ": truncation never rounds up";
      }
    }
  }
}

TEST(McProtocol, ReplyFieldsRoundTripWithinOneQuantum) {
  const mc_ranges r = ranges(MC_FIRMWARE_V2);
  for (int dlc : {MC_REPLY_DLC, MC_REPLY_DLC_EXT}) {
    for (int i = 0; i <= 4000; ++i) {
      const float s = static_cast<float>(i) / 4000.0f;
      mc_reply rep{};
      rep.motor_id = 3;
      rep.p = r.p_min + s * (r.p_max - r.p_min);
      rep.v = r.v_max - s * (r.v_max - r.v_min);
      rep.t = r.t_min + s * (r.t_max - r.t_min);
      rep.headroom_V = s * MC_HEADROOM_V_MAX;
      mc_frame f;
      mc_pack_reply(&rep, &r, dlc, &f);
      ASSERT_EQ(f.id, static_cast<uint32_t>(MC_ID_MASTER));
      ASSERT_EQ(f.dlc, dlc);
      mc_reply back;
      ASSERT_EQ(mc_unpack_reply(&f, &r, &back), 0);
      ASSERT_EQ(back.motor_id, 3);
      ASSERT_LE(std::fabs(back.p - rep.p), mc_quantum(r.p_min, r.p_max, MC_P_BITS) * 1.001f);
      ASSERT_LE(std::fabs(back.v - rep.v), mc_quantum(r.v_min, r.v_max, MC_V_BITS) * 1.001f);
      ASSERT_LE(std::fabs(back.t - rep.t), mc_quantum(r.t_min, r.t_max, MC_T_BITS) * 1.001f);
      if (dlc == MC_REPLY_DLC_EXT) {
        ASSERT_TRUE(back.has_headroom);
        ASSERT_LE(std::fabs(back.headroom_V - rep.headroom_V), MC_HEADROOM_V_PER_COUNT * 1.001f);
      } else {
        ASSERT_FALSE(back.has_headroom);
      }
    }
  }
}

// The firmware packs the headroom over 0..40 V: 40/255 V a count, 255 at 40 V.
TEST(McProtocol, HeadroomByteIsFortyVoltsOver255Counts) {
  mc_ranges r;
  mc_ranges_for_firmware(MC_FIRMWARE_V2, &r);
  const struct { float volts; int count; } cases[] = {{0.0f, 0}, {10.0f, 63}, {13.8564f, 88}, {20.0f, 127}, {40.0f, 255}, {55.0f, 255}};
  for (const auto& c : cases) {
    mc_reply rep{};
    rep.motor_id = 1;
    rep.headroom_V = c.volts;
    mc_frame f;
    mc_pack_reply(&rep, &r, MC_REPLY_DLC_EXT, &f);
    EXPECT_EQ(f.data[6], c.count) << c.volts << " V";
    mc_reply back;
    ASSERT_EQ(mc_unpack_reply(&f, &r, &back), 0);
    EXPECT_NEAR(back.headroom_V, c.count * 40.0 / 255.0, 1e-5);
  }
  EXPECT_NEAR(MC_HEADROOM_V_PER_COUNT, 40.0 / 255.0, 1e-7);
}

// The firmware's packing without clamping: in range it is byte-identical to the clamping one; beyond a
// range the count wraps in its field, and a torque count past 4095 spills into the velocity's low nibble.
TEST(McProtocol, UnclampedReplyMatchesInRangeAndWrapsBeyond) {
  mc_ranges r;
  mc_ranges_for_firmware(MC_FIRMWARE_V2, &r);
  for (int k = 0; k <= 50; ++k) {
    const float s = k / 50.0f;
    mc_reply rep{};
    rep.motor_id = 2;
    rep.p = r.p_min + s * (r.p_max - r.p_min);
    rep.v = r.v_max - s * (r.v_max - r.v_min);
    rep.t = r.t_min + s * (r.t_max - r.t_min);
    rep.headroom_V = s * 40.0f;
    mc_frame a, b;
    mc_pack_reply(&rep, &r, MC_REPLY_DLC_EXT, &a);
    mc_pack_reply_unclamped(&rep, &r, MC_REPLY_DLC_EXT, &b);
    for (int i = 0; i < 7; ++i) ASSERT_EQ(a.data[i], b.data[i]) << "k " << k << " byte " << i;
  }
  mc_reply rep{};
  rep.motor_id = 1;
  rep.p = 13.0f;   // beyond +12.5
  rep.v = 0.0f;
  rep.t = 19.0f;   // beyond +18
  mc_frame f;
  mc_pack_reply_unclamped(&rep, &r, MC_REPLY_DLC, &f);
  const int32_t p = mc_float_to_int_unclamped(13.0f, r.p_min, r.p_max, 16);
  const int32_t v = mc_float_to_int_unclamped(0.0f, r.v_min, r.v_max, 12);
  const int32_t t = mc_float_to_int_unclamped(19.0f, r.t_min, r.t_max, 12);
  ASSERT_GT(p, 65535);
  ASSERT_GT(t, 4095);
  EXPECT_EQ(f.data[1], (p >> 8) & 0xFF);
  EXPECT_EQ(f.data[2], p & 0xFF);
  EXPECT_EQ(f.data[4], (((v & 0xF) << 4) + (t >> 8)) & 0xFF) << "the firmware's sum, spilling into v";
  EXPECT_EQ(f.data[5], t & 0xFF);
  mc_reply back;
  ASSERT_EQ(mc_unpack_reply(&f, &r, &back), 0);
  EXPECT_LT(back.p, 0.0f) << "+13 rad wraps to the bottom of the field";
  // negative counts wrap too
  rep.p = -13.0f;
  mc_pack_reply_unclamped(&rep, &r, MC_REPLY_DLC, &f);
  ASSERT_EQ(mc_unpack_reply(&f, &r, &back), 0);
  EXPECT_GT(back.p, 0.0f);
  EXPECT_EQ(mc_float_to_int_unclamped(NAN, r.p_min, r.p_max, 16), 0);
}

// A torque field of +-40 N m (I_MAX KT GR of a motor at other flash values) round-trips within a quantum.
TEST(McProtocol, ConfiguredTorqueRangeRoundTripsWithinAQuantum) {
  mc_ranges r;
  mc_ranges_symmetric(12.5f, 65.0f, 500.0f, 5.0f, 40.0f, &r);
  const float q = mc_quantum(r.t_min, r.t_max, MC_T_BITS);
  EXPECT_NEAR(q, 80.0f / 4095.0f, 1e-7f);
  for (int k = 0; k <= 400; ++k) {
    const float t = -40.0f + k * 0.2f;
    mc_command c{0.0f, 0.0f, 0.0f, 0.0f, t};
    mc_frame f;
    mc_pack_command(1, &c, &r, &f);
    mc_command back;
    ASSERT_EQ(mc_unpack_command(&f, &r, &back), 0);
    ASSERT_LE(std::fabs(back.t_ff - t), q * 1.001f) << t;
    mc_reply rep{};
    rep.motor_id = 1;
    rep.t = t;
    mc_pack_reply(&rep, &r, MC_REPLY_DLC_EXT, &f);
    mc_reply rb;
    ASSERT_EQ(mc_unpack_reply(&f, &r, &rb), 0);
    ASSERT_LE(std::fabs(rb.t - t), q * 1.001f) << t;
  }
}

TEST(McProtocol, OutOfRangeValuesClamp) {
  const mc_ranges r = ranges(MC_FIRMWARE_V1);
  mc_command c{100.0f, -1000.0f, 1e6f, -3.0f, 50.0f};
  mc_frame f;
  mc_pack_command(1, &c, &r, &f);
  mc_command back;
  mc_unpack_command(&f, &r, &back);
  EXPECT_FLOAT_EQ(back.p_des, r.p_max);
  EXPECT_FLOAT_EQ(back.v_des, r.v_min);
  EXPECT_FLOAT_EQ(back.kp, r.kp_max);
  EXPECT_FLOAT_EQ(back.kd, r.kd_min);
  EXPECT_FLOAT_EQ(back.t_ff, r.t_max);
  EXPECT_EQ(mc_float_to_uint(std::numeric_limits<float>::quiet_NaN(), -1.0f, 1.0f, 12), 0u);
  EXPECT_EQ(mc_float_to_uint(std::numeric_limits<float>::infinity(), -1.0f, 1.0f, 12), 4095u);
}

// The documented byte layout, checked on hand-computed values.
TEST(McProtocol, CommandByteLayout) {
  const mc_ranges r = ranges(MC_FIRMWARE_V2);
  // p = 0 -> (12.5 * 65535 / 25) = 32767 = 0x7FFF; v = 0 -> 2047 = 0x7FF; kp = 500 -> 0xFFF;
  // kd = 0 -> 0x000; t = 18 -> 0xFFF.
  mc_command c{0.0f, 0.0f, 500.0f, 0.0f, 18.0f};
  mc_frame f;
  mc_pack_command(1, &c, &r, &f);
  const uint8_t expect[8] = {0x7F, 0xFF, 0x7F, 0xFF, 0xFF, 0x00, 0x0F, 0xFF};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[i], expect[i]) << "byte " << i;

  mc_reply rep{};
  rep.motor_id = 2;
  rep.p = 12.5f;   // 0xFFFF
  rep.v = -65.0f;  // 0x000
  rep.t = 18.0f;   // 0xFFF
  mc_pack_reply(&rep, &r, MC_REPLY_DLC, &f);
  const uint8_t expect_rep[6] = {0x02, 0xFF, 0xFF, 0x00, 0x0F, 0xFF};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.data[i], expect_rep[i]) << "byte " << i;
}

TEST(McProtocol, CommandAtTheTopOfEveryRangeIsNeverASpecialFrame) {
  const mc_ranges r = ranges(MC_FIRMWARE_V2);
  const mc_command c{r.p_max, r.v_max, r.kp_max, r.kd_max, r.t_max};
  mc_frame f;
  mc_pack_command(1, &c, &r, &f);
  EXPECT_EQ(mc_classify_special(&f), MC_NOT_SPECIAL);
  mc_command back;
  mc_unpack_command(&f, &r, &back);
  EXPECT_FLOAT_EQ(back.kp, r.kp_max);
  EXPECT_NEAR(back.kd, r.kd_max, 1.001f * mc_quantum(r.kd_min, r.kd_max, MC_KD_BITS));
  EXPECT_LT(back.kd, r.kd_max);
  EXPECT_FLOAT_EQ(back.t_ff, r.t_max);
}

TEST(McProtocol, SpecialFrames) {
  mc_frame f;
  mc_pack_special(3, MC_SPECIAL_ENTER_MOTOR, &f);
  EXPECT_EQ(f.dlc, 8);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[i], 0xFF);
  EXPECT_EQ(f.data[7], 0xFC);
  EXPECT_EQ(mc_classify_special(&f), MC_ENTER_MOTOR);
  mc_pack_special(3, MC_SPECIAL_EXIT_MOTOR, &f);
  EXPECT_EQ(mc_classify_special(&f), MC_EXIT_MOTOR);
  mc_pack_special(3, MC_SPECIAL_SET_ZERO, &f);
  EXPECT_EQ(mc_classify_special(&f), MC_SET_ZERO);
  mc_pack_special(3, 0xAB, &f);
  EXPECT_EQ(mc_classify_special(&f), MC_SPECIAL_UNKNOWN);
  f.data[2] = 0xFE;
  EXPECT_EQ(mc_classify_special(&f), MC_NOT_SPECIAL);
  f.dlc = 7;
  EXPECT_EQ(mc_unpack_command(&f, nullptr, nullptr), -1);
}

}  // namespace
