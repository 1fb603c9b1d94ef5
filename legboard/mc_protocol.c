/* Mini Cheetah motor-controller protocol: fixed point and frame layout (see mc_protocol.h). */
#include "legboard/mc_protocol.h"

#include <string.h>

int mc_ranges_for_firmware(mc_firmware fw, mc_ranges* out) {
  mc_ranges_symmetric(12.5f, fw == MC_FIRMWARE_V1 ? 45.0f : 65.0f, 500.0f, 5.0f, 18.0f, out);
  return (fw == MC_FIRMWARE_V1 || fw == MC_FIRMWARE_V2) ? 0 : -1;
}

int mc_reply_dlc_for_firmware(mc_firmware fw) { return fw == MC_FIRMWARE_V1 ? MC_REPLY_DLC : MC_REPLY_DLC_EXT; }

void mc_ranges_symmetric(float p_max, float v_max, float kp_max, float kd_max, float t_max, mc_ranges* out) {
  out->p_min = -p_max;
  out->p_max = p_max;
  out->v_min = -v_max;
  out->v_max = v_max;
  out->kp_min = 0.0f;
  out->kp_max = kp_max;
  out->kd_min = 0.0f;
  out->kd_max = kd_max;
  out->t_min = -t_max;
  out->t_max = t_max;
}

int mc_firmware_parse(const char* text, mc_firmware* out) {
  if (text == NULL) return -1;
  if (strcmp(text, "v1") == 0) {
    *out = MC_FIRMWARE_V1;
    return 0;
  }
  if (strcmp(text, "v2") == 0) {
    *out = MC_FIRMWARE_V2;
    return 0;
  }
  return -1;
}

static uint32_t max_count(int bits) { return (bits >= 32) ? 0xFFFFFFFFu : ((1u << bits) - 1u); }

uint32_t mc_float_to_uint(float x, float min, float max, int bits) {
  const float span = max - min;
  /* NaN fails both comparisons: it lands on min, never on an undefined cast. */
  if (!(x >= min)) x = min;
  if (x > max) x = max;
  if (!(span > 0.0f)) return 0;
  {
    const float scaled = (x - min) * (float)max_count(bits) / span;
    uint32_t u = (uint32_t)scaled;
    if (u > max_count(bits)) u = max_count(bits);
    return u;
  }
}

float mc_uint_to_float(uint32_t u, float min, float max, int bits) {
  const float span = max - min;
  if (u > max_count(bits)) u = max_count(bits);
  return (float)u * span / (float)max_count(bits) + min;
}

int32_t mc_float_to_int_unclamped(float x, float min, float max, int bits) {
  const float span = max - min;
  float scaled;
  if (!(span > 0.0f)) return 0;
  scaled = (x - min) * (float)max_count(bits) / span;
  if (!(scaled == scaled)) return 0; /* NaN */
  if (scaled > 1073741824.0f) scaled = 1073741824.0f;
  if (scaled < -1073741824.0f) scaled = -1073741824.0f;
  return (int32_t)scaled;
}

float mc_quantum(float min, float max, int bits) { return (max - min) / (float)max_count(bits); }

void mc_pack_command(uint32_t id, const mc_command* c, const mc_ranges* r, mc_frame* out) {
  const uint32_t p = mc_float_to_uint(c->p_des, r->p_min, r->p_max, MC_P_BITS);
  const uint32_t v = mc_float_to_uint(c->v_des, r->v_min, r->v_max, MC_V_BITS);
  const uint32_t kp = mc_float_to_uint(c->kp, r->kp_min, r->kp_max, MC_KP_BITS);
  const uint32_t kd = mc_float_to_uint(c->kd, r->kd_min, r->kd_max, MC_KD_BITS);
  const uint32_t t = mc_float_to_uint(c->t_ff, r->t_min, r->t_max, MC_T_BITS);
  out->id = id;
  out->dlc = MC_COMMAND_DLC;
  out->data[0] = (uint8_t)(p >> 8);
  out->data[1] = (uint8_t)(p & 0xFF);
  out->data[2] = (uint8_t)(v >> 4);
  out->data[3] = (uint8_t)(((v & 0xF) << 4) | (kp >> 8));
  out->data[4] = (uint8_t)(kp & 0xFF);
  out->data[5] = (uint8_t)(kd >> 4);
  out->data[6] = (uint8_t)(((kd & 0xF) << 4) | (t >> 8));
  out->data[7] = (uint8_t)(t & 0xFF);
  /* Seven FF bytes mark a special frame.  A command at the top of every range would look like one, so
   * it is sent with kd one count below its maximum (the receiving firmware would drop it otherwise). */
  if (mc_classify_special(out) != MC_NOT_SPECIAL) out->data[6] = (uint8_t)(out->data[6] - 0x10);
}

int mc_unpack_command(const mc_frame* f, const mc_ranges* r, mc_command* out) {
  const uint8_t* d = f->data;
  uint32_t p, v, kp, kd, t;
  if (f->dlc != MC_COMMAND_DLC) return -1;
  p = ((uint32_t)d[0] << 8) | d[1];
  v = ((uint32_t)d[2] << 4) | (d[3] >> 4);
  kp = ((uint32_t)(d[3] & 0xF) << 8) | d[4];
  kd = ((uint32_t)d[5] << 4) | (d[6] >> 4);
  t = ((uint32_t)(d[6] & 0xF) << 8) | d[7];
  out->p_des = mc_uint_to_float(p, r->p_min, r->p_max, MC_P_BITS);
  out->v_des = mc_uint_to_float(v, r->v_min, r->v_max, MC_V_BITS);
  out->kp = mc_uint_to_float(kp, r->kp_min, r->kp_max, MC_KP_BITS);
  out->kd = mc_uint_to_float(kd, r->kd_min, r->kd_max, MC_KD_BITS);
  out->t_ff = mc_uint_to_float(t, r->t_min, r->t_max, MC_T_BITS);
  return 0;
}

void mc_pack_special(uint32_t id, uint8_t code, mc_frame* out) {
  out->id = id;
  out->dlc = MC_COMMAND_DLC;
  memset(out->data, MC_SPECIAL_PREFIX, 7);
  out->data[7] = code;
}

mc_special mc_classify_special(const mc_frame* f) {
  int i;
  if (f->dlc != MC_COMMAND_DLC) return MC_NOT_SPECIAL;
  for (i = 0; i < 7; ++i)
    if (f->data[i] != MC_SPECIAL_PREFIX) return MC_NOT_SPECIAL;
  switch (f->data[7]) {
    case MC_SPECIAL_ENTER_MOTOR: return MC_ENTER_MOTOR;
    case MC_SPECIAL_EXIT_MOTOR: return MC_EXIT_MOTOR;
    case MC_SPECIAL_SET_ZERO: return MC_SET_ZERO;
    default: return MC_SPECIAL_UNKNOWN;
  }
}

/* The reply layout on counts as the firmware writes it: with counts in range the sum in byte 4 is the OR of
 * two nibbles; out of range, every byte keeps the low 8 bits of its expression (two's complement, so the
 * unsigned shifts give the same low bits as the firmware's signed ones). */
static void put_reply(uint8_t motor_id, int32_t p, int32_t v, int32_t t, int dlc, int32_t headroom, mc_frame* out) {
  const uint32_t up = (uint32_t)p, uv = (uint32_t)v, ut = (uint32_t)t;
  out->id = MC_ID_MASTER;
  out->dlc = (dlc == MC_REPLY_DLC_EXT) ? MC_REPLY_DLC_EXT : MC_REPLY_DLC;
  memset(out->data, 0, sizeof out->data);
  out->data[0] = motor_id;
  out->data[1] = (uint8_t)((up >> 8) & 0xFF);
  out->data[2] = (uint8_t)(up & 0xFF);
  out->data[3] = (uint8_t)((uv >> 4) & 0xFF);
  out->data[4] = (uint8_t)((((uv & 0xF) << 4) + (ut >> 8)) & 0xFF);
  out->data[5] = (uint8_t)(ut & 0xFF);
  if (out->dlc == MC_REPLY_DLC_EXT) out->data[6] = (uint8_t)((uint32_t)headroom & 0xFF);
}

void mc_pack_reply(const mc_reply* rep, const mc_ranges* r, int dlc, mc_frame* out) {
  put_reply(rep->motor_id, (int32_t)mc_float_to_uint(rep->p, r->p_min, r->p_max, MC_P_BITS),
            (int32_t)mc_float_to_uint(rep->v, r->v_min, r->v_max, MC_V_BITS),
            (int32_t)mc_float_to_uint(rep->t, r->t_min, r->t_max, MC_T_BITS), dlc,
            (int32_t)mc_float_to_uint(rep->headroom_V, 0.0f, MC_HEADROOM_V_MAX, 8), out);
}

void mc_pack_reply_unclamped(const mc_reply* rep, const mc_ranges* r, int dlc, mc_frame* out) {
  put_reply(rep->motor_id, mc_float_to_int_unclamped(rep->p, r->p_min, r->p_max, MC_P_BITS),
            mc_float_to_int_unclamped(rep->v, r->v_min, r->v_max, MC_V_BITS),
            mc_float_to_int_unclamped(rep->t, r->t_min, r->t_max, MC_T_BITS), dlc,
            mc_float_to_int_unclamped(rep->headroom_V, 0.0f, MC_HEADROOM_V_MAX, 8), out);
}

int mc_unpack_reply(const mc_frame* f, const mc_ranges* r, mc_reply* out) {
  const uint8_t* d = f->data;
  uint32_t p, v, t;
  if (f->id != MC_ID_MASTER || (f->dlc != MC_REPLY_DLC && f->dlc != MC_REPLY_DLC_EXT)) return -1;
  p = ((uint32_t)d[1] << 8) | d[2];
  v = ((uint32_t)d[3] << 4) | (d[4] >> 4);
  t = ((uint32_t)(d[4] & 0xF) << 8) | d[5];
  out->motor_id = d[0];
  out->p = mc_uint_to_float(p, r->p_min, r->p_max, MC_P_BITS);
  out->v = mc_uint_to_float(v, r->v_min, r->v_max, MC_V_BITS);
  out->t = mc_uint_to_float(t, r->t_min, r->t_max, MC_T_BITS);
  out->has_headroom = (f->dlc == MC_REPLY_DLC_EXT);
  out->headroom_V = out->has_headroom ? mc_uint_to_float(d[6], 0.0f, MC_HEADROOM_V_MAX, 8) : 0.0f;
  return 0;
}
