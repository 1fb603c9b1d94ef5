/* CAN transports: one interface above SocketCAN raw sockets, a UDP-multicast loopback bus for kernels
 * without AF_CAN, and an in-memory bus for in-process use.  All carry `struct can_frame` (linux/can.h)
 * byte for byte.  C99, no globals; a transport belongs to one thread.
 *
 * Addresses:
 *   socketcan:<ifname>        raw CAN socket on an interface (can0, vcan1, ...)
 *   udp:<bus>                 loopback multicast bus named <bus>; acceptance lanes 239.255.67.16-32, port from the name
 *                             (a trailing number N gives port 17600 + N, e.g. udp:can2 -> 17602)
 *   udp:<bus>@<port>          the same with an explicit port
 *   udp:<bus>@<host>:<port>[/<bind>[:<bport>]]
 *                             point to point across hosts: each frame one unicast datagram to the peer
 *                             <host>:<port> (IPv4 address or name); frames are heard on <bind>:<bport>
 *                             (default 0.0.0.0 and the peer's port); see can_udp_parse
 *   mem:<bus>                 in-process bus <bus> of the hub given in the options */
#ifndef LEGBOARD_CAN_TRANSPORT_H
#define LEGBOARD_CAN_TRANSPORT_H

#include <linux/can.h>
#include <stddef.h>
#include <stdint.h>

#include "legboard/mc_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct can_transport can_transport;
typedef struct can_mem_hub can_mem_hub;

enum { CAN_TRANSPORT_MAX_FILTERS = 16 };

typedef struct can_transport_options {
  uint32_t filter_ids[CAN_TRANSPORT_MAX_FILTERS]; /* accept only frames with these standard ids */
  int num_filter_ids;                             /* 0: accept every id */
  int rcvbuf_bytes;     /* socket receive buffer asked for (SO_RCVBUFFORCE, then SO_RCVBUF) */
  int receive_own;      /* 1: also receive this endpoint's own frames (default 0, as a CAN node) */
  can_mem_hub* mem_hub; /* required for mem: addresses */
} can_transport_options;

typedef struct can_transport_stats {
  uint64_t tx_frames;
  uint64_t rx_frames;      /* delivered to the caller */
  uint64_t rx_filtered;    /* dropped by the id filter (UDP and mem; SocketCAN filters in the kernel) */
  uint64_t error_frames;   /* CAN error frames seen (SocketCAN) */
  uint64_t rx_malformed;   /* datagrams that were not a struct can_frame */
  uint64_t tx_errors;
  uint64_t rx_overflow;    /* frames lost to a full queue (mem) */
  uint32_t last_error_class; /* can_id & CAN_ERR_MASK of the last error frame */
} can_transport_stats;

void can_transport_options_default(can_transport_options* opt);

/* Opens a transport; returns 0, or -1 with one line in err. */
int can_transport_open(const char* address, const can_transport_options* opt, can_transport** out,
                       char* err, size_t err_len);
void can_transport_close(can_transport* t); /* NULL is a no-op */

/* Returns 0, or -1 (message in can_transport_last_error). */
int can_transport_send(can_transport* t, const struct can_frame* f);
/* Waits up to timeout_ms (0: poll, <0: forever).  Returns 1 with a frame, 0 on timeout, -1 on error.
 * Error frames are counted in the stats and not returned. */
int can_transport_recv(can_transport* t, struct can_frame* f, int timeout_ms);
/* A descriptor that becomes readable when frames may be waiting (-1 for mem). */
int can_transport_fd(const can_transport* t);
void can_transport_get_stats(const can_transport* t, can_transport_stats* out);
const char* can_transport_last_error(const can_transport* t);
const char* can_transport_address(const can_transport* t);

/* In-memory hub: up to max_buses named buses, max_endpoints endpoints each, queue_frames per endpoint.
 * All memory is taken here and at open; send and receive never allocate. */
can_mem_hub* can_mem_hub_create(int max_buses, int max_endpoints, int queue_frames);
void can_mem_hub_destroy(can_mem_hub* hub); /* close its transports first; NULL is a no-op */

/* The part of a udp: address after "udp:", parsed.  peer_host is empty for the loopback multicast
 * forms (udp:<bus>, udp:<bus>@<port>). */
typedef struct can_udp_spec {
  char bus[64];
  int port;            /* the loopback bus's port, or the peer's port */
  char peer_host[64];  /* "" for the loopback bus */
  char bind_host[64];  /* listening address of the point-to-point form ("0.0.0.0" by default) */
  int bind_port;       /* listening port of the point-to-point form (default: port) */
} can_udp_spec;

/* Parses "<bus>", "<bus>@<port>" or "<bus>@<host>:<port>[/<bind>[:<bport>]]" (no name lookup here).
 * Returns 0, or -1 with one line in err naming the bad part. */
int can_udp_parse(const char* spec, can_udp_spec* out, char* err, size_t err_len);

/* The k-th of consecutive point-to-point buses from "udp:<bus>@<host>:<port>[/<bind>[:<bport>]]": the
 * bus name's trailing number, the peer's port and the listening port (when given) plus k, e.g. k = 1:
 * udp:can0@10.0.0.2:17600 -> udp:can1@10.0.0.2:17601.  Returns 0, or -1 with one line in err. */
int can_udp_address_plus(const char* address, int k, char* out, size_t out_len, char* err, size_t err_len);

/* Conversions between the protocol's frame and the wire struct. */
void can_frame_from_mc(const mc_frame* in, struct can_frame* out);
void can_frame_to_mc(const struct can_frame* in, mc_frame* out);

#ifdef __cplusplus
}
#endif

#endif /* LEGBOARD_CAN_TRANSPORT_H */
