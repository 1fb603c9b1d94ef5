/* Loopback UDP-multicast CAN bus for kernels without AF_CAN.
 * Every endpoint of bus <name> joins one multicast group/port on the loopback interface with TTL 0, so
 * each datagram (one struct can_frame, 16 bytes, exactly as SocketCAN carries it) reaches every other
 * endpoint on this host, like a frame on a shared bus.  An endpoint sends from its own socket and drops
 * datagrams from that socket's port, as a CAN node does not see its own frames. */
#define _DEFAULT_SOURCE
#include "legboard/can_transport_impl.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#define CAN_UDP_GROUP "239.255.67.1"
enum { CAN_UDP_PORT_BASE = 17600, CAN_UDP_PORT_HASHED = 18000, CAN_UDP_PORT_SPAN = 2000 };

typedef struct can_udp {
  int tx_fd;
  uint16_t tx_port; /* host order: our own datagrams come from here */
  struct sockaddr_in group;
} can_udp;

/* Port of a bus name: a trailing number N gives BASE + N (can0..3 -> 17600..17603), any other name an
 * FNV-1a hash into [HASHED, HASHED + SPAN). */
static int bus_port(const char* bus, char* err, size_t err_len) {
  const char* at = strchr(bus, '@');
  size_t len = at ? (size_t)(at - bus) : strlen(bus);
  size_t i = len;
  if (at) {
    char* end = NULL;
    long p = strtol(at + 1, &end, 10);
    if (end == at + 1 || *end != '\0' || p < 1024 || p > 65535) {
      snprintf(err, err_len, "udp:%s: port after '@' must be 1024..65535", bus);
      return -1;
    }
    return (int)p;
  }
  if (len == 0) {
    snprintf(err, err_len, "udp: empty bus name");
    return -1;
  }
  while (i > 0 && isdigit((unsigned char)bus[i - 1])) --i;
  if (i < len && len - i <= 3) return CAN_UDP_PORT_BASE + atoi(bus + i);
  {
    uint32_t h = 2166136261u;
    for (i = 0; i < len; ++i) h = (h ^ (uint8_t)bus[i]) * 16777619u;
    return CAN_UDP_PORT_HASHED + (int)(h % CAN_UDP_PORT_SPAN);
  }
}

static int udp_send(can_transport* t, const struct can_frame* f) {
  can_udp* u = (can_udp*)t->impl;
  for (;;) {
    ssize_t n = sendto(u->tx_fd, f, sizeof *f, 0, (const struct sockaddr*)&u->group, sizeof u->group);
    if (n == (ssize_t)sizeof *f) return 0;
    if (n < 0 && errno == EINTR) continue;
    can_transport_set_error(t, "%s: sendto: %s", t->address, n < 0 ? strerror(errno) : "short write");
    return -1;
  }
}

static int udp_recv(can_transport* t, struct can_frame* f, int timeout_ms) {
  can_udp* u = (can_udp*)t->impl;
  const long long deadline = can_transport_deadline_ms(timeout_ms);
  for (;;) {
    struct pollfd p = {t->fd, POLLIN, 0};
    struct sockaddr_in from;
    socklen_t from_len = sizeof from;
    unsigned char buf[sizeof(struct can_frame) + 1];
    ssize_t n;
    int pr = poll(&p, 1, can_transport_remaining_ms(deadline));
    if (pr < 0) {
      if (errno == EINTR) return 0;
      can_transport_set_error(t, "%s: poll: %s", t->address, strerror(errno));
      return -1;
    }
    if (pr == 0) return 0;
    n = recvfrom(t->fd, buf, sizeof buf, 0, (struct sockaddr*)&from, &from_len);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) return 0;
      can_transport_set_error(t, "%s: recvfrom: %s", t->address, strerror(errno));
      return -1;
    }
    if (!t->opt.receive_own && ntohs(from.sin_port) == u->tx_port &&
        from.sin_addr.s_addr == htonl(INADDR_LOOPBACK))
      continue;
    if (n != (ssize_t)sizeof *f) {
      t->stats.rx_malformed++;
      continue;
    }
    memcpy(f, buf, sizeof *f);
    if (f->can_id & CAN_ERR_FLAG) {
      t->stats.error_frames++;
      t->stats.last_error_class = f->can_id & CAN_ERR_MASK;
      continue;
    }
    if (!can_transport_id_accepted(&t->opt, f->can_id)) {
      t->stats.rx_filtered++;
      continue;
    }
    return 1;
  }
}

static void udp_close(can_transport* t) {
  can_udp* u = (can_udp*)t->impl;
  if (t->fd >= 0) close(t->fd);
  if (u) {
    if (u->tx_fd >= 0) close(u->tx_fd);
    free(u);
  }
  t->fd = -1;
  t->impl = NULL;
}

static const can_transport_ops k_udp_ops = {udp_send, udp_recv, udp_close};

int can_udp_open(can_transport* t, const char* bus, char* err, size_t err_len) {
  int port = bus_port(bus, err, err_len);
  int one = 1, ttl = 0;
  unsigned char loop = 1;
  struct sockaddr_in addr;
  struct ip_mreq mreq;
  struct in_addr lo;
  socklen_t len = sizeof addr;
  can_udp* u;
  if (port < 0) return -1;
  u = (can_udp*)calloc(1, sizeof *u);
  if (u == NULL) {
    snprintf(err, err_len, "udp:%s: out of memory", bus);
    return -1;
  }
  u->tx_fd = -1;
  t->impl = u;
  t->ops = &k_udp_ops;
  lo.s_addr = htonl(INADDR_LOOPBACK);
  t->fd = socket(AF_INET, SOCK_DGRAM, 0);
  u->tx_fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (t->fd < 0 || u->tx_fd < 0) {
    snprintf(err, err_len, "udp:%s: socket: %s", bus, strerror(errno));
    udp_close(t);
    return -1;
  }
  memset(&u->group, 0, sizeof u->group);
  u->group.sin_family = AF_INET;
  u->group.sin_port = htons((uint16_t)port);
  inet_pton(AF_INET, CAN_UDP_GROUP, &u->group.sin_addr);
  memset(&addr, 0, sizeof addr);
  addr.sin_family = AF_INET;
  addr.sin_port = htons((uint16_t)port);
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  mreq.imr_multiaddr = u->group.sin_addr;
  mreq.imr_interface = lo;
  if (setsockopt(t->fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0 ||
      bind(t->fd, (struct sockaddr*)&addr, sizeof addr) < 0 ||
      setsockopt(t->fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) < 0) {
    snprintf(err, err_len, "udp:%s: joining %s:%d on loopback: %s", bus, CAN_UDP_GROUP, port, strerror(errno));
    udp_close(t);
    return -1;
  }
  if (t->opt.rcvbuf_bytes > 0) {
    int size = t->opt.rcvbuf_bytes;
    if (setsockopt(t->fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) < 0)
      (void)setsockopt(t->fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  }
  memset(&addr, 0, sizeof addr);
  addr.sin_family = AF_INET;
  addr.sin_addr = lo;
  addr.sin_port = 0;
  if (setsockopt(u->tx_fd, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof lo) < 0 ||
      setsockopt(u->tx_fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) < 0 ||
      setsockopt(u->tx_fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) < 0 ||
      bind(u->tx_fd, (struct sockaddr*)&addr, sizeof addr) < 0 ||
      getsockname(u->tx_fd, (struct sockaddr*)&addr, &len) < 0) {
    snprintf(err, err_len, "udp:%s: sender socket: %s", bus, strerror(errno));
    udp_close(t);
    return -1;
  }
  u->tx_port = ntohs(addr.sin_port);
  return 0;
}
