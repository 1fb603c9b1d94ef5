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
      rep.headroom_V = s * 50.0f;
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
