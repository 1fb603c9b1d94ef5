/* Mini Cheetah motor-controller CAN protocol: frame layout, ranges, pack/unpack.
 * C99, no allocation, no globals.  Shared by the leg-board firmware and the host side, so both ends
 * always agree on the bytes.
 *
 * Command (host -> motor id 1..3), DLC 8, big-endian bit fields:
 *   b0 p[15:8] | b1 p[7:0] | b2 v[11:4] | b3 v[3:0]<<4 | kp[11:8] | b4 kp[7:0] | b5 kd[11:4]
 *   | b6 kd[3:0]<<4 | t[11:8] | b7 t[7:0]
 * Reply (motor -> master id 0), DLC 6 (7 with the voltage-headroom byte):
 *   b0 motor id | b1 p[15:8] | b2 p[7:0] | b3 v[11:4] | b4 v[3:0]<<4 | i[11:8] | b5 i[7:0] [| b6 headroom]
 *   (the "current" field carries torque in N m over the torque range).
 * Special frames: FF FF FF FF FF FF FF xx with xx = FC enter motor mode, FD exit, FE set zero.
 * Fixed point: u = (int)((x - min) * (2^bits - 1) / (max - min)) after clamping x to [min, max]. */
#ifndef LEGBOARD_MC_PROTOCOL_H
#define LEGBOARD_MC_PROTOCOL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
  MC_ID_MASTER = 0,         /* replies go to this id */
  MC_ID_ABAD = 1,
  MC_ID_HIP = 2,
  MC_ID_KNEE = 3,
  MC_MOTORS_PER_LEG = 3,
  MC_COMMAND_DLC = 8,
  MC_REPLY_DLC = 6,
  MC_REPLY_DLC_EXT = 7,     /* newer firmware: b6 = voltage headroom */
  MC_SPECIAL_PREFIX = 0xFF, /* bytes 0..6 of a special frame */
  MC_SPECIAL_ENTER_MOTOR = 0xFC,
  MC_SPECIAL_EXIT_MOTOR = 0xFD,
  MC_SPECIAL_SET_ZERO = 0xFE,
  MC_P_BITS = 16,
  MC_V_BITS = 12,
  MC_KP_BITS = 12,
  MC_KD_BITS = 12,
  MC_T_BITS = 12
};

/* Voltage headroom byte of the 7-byte reply: the firmware packs it over 0 .. 40 V (40/255 V a count). */
#define MC_HEADROOM_V_MAX 40.0f
#define MC_HEADROOM_V_PER_COUNT (MC_HEADROOM_V_MAX / 255.0f)

/* A classic CAN frame as the protocol sees it (the transports carry it as struct can_frame). */
typedef struct mc_frame {
  uint32_t id;      /* 11-bit standard id */
  uint8_t dlc;      /* 0..8 */
  uint8_t data[8];
} mc_frame;

/* Firmware generations differ in the published velocity range and the reply's length. */
typedef enum mc_firmware {
  MC_FIRMWARE_V1 = 1, /* older firmware: v +-45 rad/s, 6-byte reply */
  MC_FIRMWARE_V2 = 2  /* newer firmware: v +-65 rad/s, 7-byte reply with the voltage headroom */
} mc_firmware;

/* Field ranges; master and motor must agree. */
typedef struct mc_ranges {
  float p_min, p_max;    /* [rad] */
  float v_min, v_max;    /* [rad/s] */
  float kp_min, kp_max;  /* [N m/rad] */
  float kd_min, kd_max;  /* [N m s/rad] */
  float t_min, t_max;    /* [N m] */
} mc_ranges;

/* The published ranges for a firmware generation (p +-12.5, kp 0..500, kd 0..5, t +-18, v per generation).
 * Returns 0, or -1 for an unknown generation (ranges then hold the V2 values). */
int mc_ranges_for_firmware(mc_firmware fw, mc_ranges* out);

/* The reply length a generation sends: MC_REPLY_DLC for v1, MC_REPLY_DLC_EXT for v2. */
int mc_reply_dlc_for_firmware(mc_firmware fw);

/* Ranges as a motor's settings give them: p +-p_max, v +-v_max, kp 0..kp_max, kd 0..kd_max, t +-t_max (the
 * firmware derives t_max = I_MAX KT GR from its flash settings). */
void mc_ranges_symmetric(float p_max, float v_max, float kp_max, float kd_max, float t_max, mc_ranges* out);

/* Parses "v1" / "v2"; returns 0 or -1. */
int mc_firmware_parse(const char* text, mc_firmware* out);

/* One pair of fixed-point functions used for every field.  x is clamped to [min, max] first (NaN maps to
 * min); bits in 1..16. */
uint32_t mc_float_to_uint(float x, float min, float max, int bits);
float mc_uint_to_float(uint32_t u, float min, float max, int bits);
/* The firmware's own conversion: no clamping, so a value outside [min, max] gives a count outside
 * 0 .. 2^bits - 1 that wraps when its bits are packed (the reply of a real motor does that).  The float is
 * bounded to +-2^30 before the integer cast (NaN gives 0) so the cast is always defined. */
int32_t mc_float_to_int_unclamped(float x, float min, float max, int bits);
/* One quantum of a field: (max - min) / (2^bits - 1). */
float mc_quantum(float min, float max, int bits);

typedef struct mc_command {
  float p_des;   /* [rad] */
  float v_des;   /* [rad/s] */
  float kp;      /* [N m/rad] */
  float kd;      /* [N m s/rad] */
  float t_ff;    /* [N m] */
} mc_command;

typedef struct mc_reply {
  uint8_t motor_id;
  float p;           /* [rad] */
  float v;           /* [rad/s] */
  float t;           /* [N m] */
  float headroom_V;  /* [V], only in the 7-byte reply (0 otherwise) */
  int has_headroom;  /* 1 when decoded from / to be packed into a 7-byte reply */
} mc_reply;

typedef enum mc_special {
  MC_NOT_SPECIAL = 0,
  MC_ENTER_MOTOR = MC_SPECIAL_ENTER_MOTOR,
  MC_EXIT_MOTOR = MC_SPECIAL_EXIT_MOTOR,
  MC_SET_ZERO = MC_SPECIAL_SET_ZERO,
  MC_SPECIAL_UNKNOWN = 0x100 /* FF x7 followed by a byte that is none of the above */
} mc_special;

/* Command frame to motor `id`.  Values are clamped to the ranges before packing.  A command whose first
 * seven bytes would all be FF (every field at its maximum) is sent with kd one count lower, so it can
 * never be taken for a special frame. */
void mc_pack_command(uint32_t id, const mc_command* cmd, const mc_ranges* r, mc_frame* out);
/* Returns 0, or -1 when the frame is not a DLC-8 frame. */
int mc_unpack_command(const mc_frame* f, const mc_ranges* r, mc_command* out);
void mc_pack_special(uint32_t id, uint8_t code, mc_frame* out);
/* Classifies a DLC-8 frame: MC_NOT_SPECIAL for an ordinary command; MC_SPECIAL_UNKNOWN for seven FF bytes
 * and a last byte none of FC/FD/FE (the firmware takes that one for an ordinary command). */
mc_special mc_classify_special(const mc_frame* f);

/* Reply to the master; dlc is MC_REPLY_DLC or MC_REPLY_DLC_EXT (any other value packs 6 bytes).  Values
 * are clamped to the ranges (a reply tool's choice); */
void mc_pack_reply(const mc_reply* rep, const mc_ranges* r, int dlc, mc_frame* out);
/* the same layout packed as the firmware packs it: out-of-range values are not clamped and wrap in their
 * bit fields (a torque count above 4095 also spills into the velocity's low nibble, as the firmware's
 * `((v & 0xF) << 4) + (t >> 8)` does). */
void mc_pack_reply_unclamped(const mc_reply* rep, const mc_ranges* r, int dlc, mc_frame* out);
/* Returns 0, or -1 when the frame is not a reply (id != master or DLC not 6/7). */
int mc_unpack_reply(const mc_frame* f, const mc_ranges* r, mc_reply* out);

#ifdef __cplusplus
}
#endif

#endif /* LEGBOARD_MC_PROTOCOL_H */
