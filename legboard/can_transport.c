/* CAN transport front end: address parsing, dispatch to the backends, common helpers. */
#define _POSIX_C_SOURCE 200809L
#include "legboard/can_transport_impl.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void can_transport_options_default(can_transport_options* opt) {
  memset(opt, 0, sizeof *opt);
  opt->rcvbuf_bytes = 1 << 20; /* frames are 16 bytes: a deep queue for slow (emulated) receivers */
}

int can_transport_id_accepted(const can_transport_options* opt, canid_t id) {
  int i;
  if (opt->num_filter_ids <= 0) return 1;
  for (i = 0; i < opt->num_filter_ids && i < CAN_TRANSPORT_MAX_FILTERS; ++i)
    if ((id & CAN_SFF_MASK) == opt->filter_ids[i] && !(id & (CAN_EFF_FLAG | CAN_ERR_FLAG))) return 1;
  return 0;
}

void can_transport_set_error(can_transport* t, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(t->error, sizeof t->error, fmt, ap);
  va_end(ap);
}

static long long now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

long long can_transport_deadline_ms(int timeout_ms) { return timeout_ms < 0 ? -1 : now_ms() + timeout_ms; }

int can_transport_remaining_ms(long long deadline_ms) {
  long long left;
  if (deadline_ms < 0) return -1;
  left = deadline_ms - now_ms();
  return left > 0 ? (int)left : 0;
}

int can_transport_open(const char* address, const can_transport_options* opt, can_transport** out,
                       char* err, size_t err_len) {
  can_transport* t;
  const char* colon;
  int rc;
  char scheme[16];
  *out = NULL;
  if (address == NULL || (colon = strchr(address, ':')) == NULL || colon == address ||
      (size_t)(colon - address) >= sizeof scheme || colon[1] == '\0') {
    snprintf(err, err_len, "bad CAN address '%s': expected socketcan:<ifname>, udp:<bus> or mem:<bus>",
             address ? address : "(null)");
    return -1;
  }
  if (strlen(address) >= CAN_TRANSPORT_ADDR_LEN) {
    snprintf(err, err_len, "CAN address too long: '%s'", address);
    return -1;
  }
  memcpy(scheme, address, (size_t)(colon - address));
  scheme[colon - address] = '\0';
  t = (can_transport*)calloc(1, sizeof *t);
  if (t == NULL) {
    snprintf(err, err_len, "out of memory opening %s", address);
    return -1;
  }
  if (opt) t->opt = *opt; else can_transport_options_default(&t->opt);
  if (t->opt.num_filter_ids > CAN_TRANSPORT_MAX_FILTERS) {
    snprintf(err, err_len, "%s: at most %d id filters", address, CAN_TRANSPORT_MAX_FILTERS);
    free(t);
    return -1;
  }
  t->fd = -1;
  strcpy(t->address, address);
  if (strcmp(scheme, "socketcan") == 0) rc = can_socketcan_open(t, colon + 1, err, err_len);
  else if (strcmp(scheme, "udp") == 0) rc = can_udp_open(t, colon + 1, err, err_len);
  else if (strcmp(scheme, "mem") == 0) rc = can_mem_open(t, colon + 1, err, err_len);
  else {
    snprintf(err, err_len, "unknown CAN transport '%s' in '%s': expected socketcan, udp or mem", scheme,
             address);
    rc = -1;
  }
  if (rc != 0) {
    free(t);
    return -1;
  }
  *out = t;
  return 0;
}

void can_transport_close(can_transport* t) {
  if (t == NULL) return;
  if (t->ops && t->ops->close) t->ops->close(t);
  free(t);
}

int can_transport_send(can_transport* t, const struct can_frame* f) {
  int rc = t->ops->send(t, f);
  if (rc == 0) t->stats.tx_frames++;
  else t->stats.tx_errors++;
  return rc;
}

int can_transport_recv(can_transport* t, struct can_frame* f, int timeout_ms) {
  int rc = t->ops->recv(t, f, timeout_ms);
  if (rc == 1) t->stats.rx_frames++;
  return rc;
}

int can_transport_fd(const can_transport* t) { return t->fd; }
void can_transport_get_stats(const can_transport* t, can_transport_stats* out) { *out = t->stats; }
const char* can_transport_last_error(const can_transport* t) { return t->error; }
const char* can_transport_address(const can_transport* t) { return t->address; }

void can_frame_from_mc(const mc_frame* in, struct can_frame* out) {
  memset(out, 0, sizeof *out);
  out->can_id = in->id & CAN_SFF_MASK;
  out->can_dlc = in->dlc > 8 ? 8 : in->dlc;
  memcpy(out->data, in->data, 8);
}

void can_frame_to_mc(const struct can_frame* in, mc_frame* out) {
  out->id = in->can_id & CAN_SFF_MASK;
  out->dlc = in->can_dlc > 8 ? 8 : in->can_dlc;
  memset(out->data, 0, sizeof out->data);
  memcpy(out->data, in->data, out->dlc);
}
