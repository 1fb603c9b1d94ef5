/* Internal: the transport vtable shared by the backends (not for users of can_transport.h). */
#ifndef LEGBOARD_CAN_TRANSPORT_IMPL_H
#define LEGBOARD_CAN_TRANSPORT_IMPL_H

#include "legboard/can_transport.h"

typedef struct can_transport_ops {
  int (*send)(can_transport* t, const struct can_frame* f);
  int (*recv)(can_transport* t, struct can_frame* f, int timeout_ms);
  void (*close)(can_transport* t);
} can_transport_ops;

enum { CAN_TRANSPORT_ERR_LEN = 256, CAN_TRANSPORT_ADDR_LEN = 128 };

struct can_transport {
  const can_transport_ops* ops;
  void* impl;
  int fd;
  can_transport_options opt;
  can_transport_stats stats;
  char address[CAN_TRANSPORT_ADDR_LEN];
  char error[CAN_TRANSPORT_ERR_LEN];
};

/* Backends: fill t->ops, t->impl, t->fd; return 0 or -1 with a message in err. */
int can_socketcan_open(can_transport* t, const char* ifname, char* err, size_t err_len);
int can_udp_open(can_transport* t, const char* bus, char* err, size_t err_len);
int can_mem_open(can_transport* t, const char* bus, char* err, size_t err_len);

/* 1 when the id passes the software filter of the options. */
int can_transport_id_accepted(const can_transport_options* opt, canid_t id);
void can_transport_set_error(can_transport* t, const char* fmt, ...);
/* Deadline helpers for receive loops that drop datagrams: a deadline from a timeout (<0: none), and the
 * milliseconds left until it for poll(). */
long long can_transport_deadline_ms(int timeout_ms);
int can_transport_remaining_ms(long long deadline_ms);

#endif
