/* Loopback UDP-multicast CAN bus for kernels without AF_CAN.
 * Bus <name> is one UDP port on the loopback interface with TTL 0, and on it 17 multicast groups, the
 * bus's acceptance lanes: a standard frame with id N goes to lane N % 16, extended and error frames to
 * lane 16.  Each datagram is one struct can_frame (16 bytes, exactly as SocketCAN carries it).  An endpoint
 * joins lane 16 and the lanes of its id filter (all lanes without one), with IP_MULTICAST_ALL off so that
 * it hears only the groups it joined: like a CAN controller's acceptance filter, the kernel then keeps
 * frames the endpoint would drop from waking it (a leg board does not wake for the other boards' replies,
 * the host not for its own commands; at 1 kHz x 12 motors that halves the datagrams delivered).  Ids that
 * share a lane are filtered here and counted (rx_filtered).  An endpoint sends from its own socket and
 * drops datagrams from that socket's port, as a CAN node does not see its own frames.
 *
 * Across hosts (udp:<bus>@<host>:<port>[/<bind>[:<bport>]]) the bus is point to point: one socket bound to
 * <bind>:<bport> (default 0.0.0.0 and the peer's port) hears frames and sends each frame as one unicast
 * datagram of the same 16 bytes to <host>:<port>.  Frames from any sender are heard; the id filter, error
 * frame counting and malformed-datagram counting are the same as on the loopback bus; a node does not hear
 * its own frames because they go to the peer only (an address naming itself as its peer is refused). */
#define _DEFAULT_SOURCE
#include "legboard/can_transport_impl.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <errno.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#define CAN_UDP_GROUP_BASE "239.255.67.16" /* lane k is this address + k */
enum { CAN_UDP_PORT_BASE = 17600, CAN_UDP_PORT_HASHED = 18000, CAN_UDP_PORT_SPAN = 2000 };
enum { CAN_UDP_LANES = 16, CAN_UDP_LANE_ALL = 16 }; /* lanes by id % 16, and the lane every endpoint hears */

typedef struct can_udp {
  int tx_fd;        /* -1 in the point-to-point form: t->fd sends too */
  int unicast;
  struct sockaddr_in peer; /* point to point: where frames go */
  uint16_t tx_port; /* host order: our own datagrams come from here */
  struct sockaddr_in group; /* lane 0; a frame's lane is added to the address */
} can_udp;

static int frame_lane(canid_t id) {
  if (id & (CAN_EFF_FLAG | CAN_ERR_FLAG)) return CAN_UDP_LANE_ALL;
  return (int)((id & CAN_SFF_MASK) % CAN_UDP_LANES);
}

/* Port of a bus name: a trailing number N gives BASE + N (can0..3 -> 17600..17603), any other name an
 * FNV-1a hash into [HASHED, HASHED + SPAN). */
static int bus_name_port(const char* bus) {
  size_t len = strlen(bus), i = len;
  while (i > 0 && isdigit((unsigned char)bus[i - 1])) --i;
  if (i < len && len - i <= 3) return CAN_UDP_PORT_BASE + atoi(bus + i);
  {
    uint32_t h = 2166136261u;
    for (i = 0; i < len; ++i) h = (h ^ (uint8_t)bus[i]) * 16777619u;
    return CAN_UDP_PORT_HASHED + (int)(h % CAN_UDP_PORT_SPAN);
  }
}

/* A port of len characters at s: 1024..65535, or -1. */
static int parse_port(const char* s, size_t len) {
  long p = 0;
  size_t i;
  if (len == 0 || len > 5) return -1;
  for (i = 0; i < len; ++i) {
    if (!isdigit((unsigned char)s[i])) return -1;
    p = p * 10 + (s[i] - '0');
  }
  return p >= 1024 && p <= 65535 ? (int)p : -1;
}

/* A host of len characters at s (an IPv4 address or a name: letters, digits, '.', '-') copied to out. */
static int copy_host(const char* s, size_t len, char* out, size_t out_len) {
  size_t i;
  if (len == 0 || len >= out_len) return -1;
  for (i = 0; i < len; ++i)
    if (!isalnum((unsigned char)s[i]) && s[i] != '.' && s[i] != '-') return -1;
  memcpy(out, s, len);
  out[len] = '\0';
  return 0;
}

int can_udp_parse(const char* spec, can_udp_spec* out, char* err, size_t err_len) {
  const char *at, *colon, *slash, *end;
  size_t len;
  memset(out, 0, sizeof *out);
  if (spec == NULL) spec = "";
  at = strchr(spec, '@');
  len = at ? (size_t)(at - spec) : strlen(spec);
  if (len == 0) {
    snprintf(err, err_len, "udp:%s: empty bus name (udp:<bus>, udp:<bus>@<port> or udp:<bus>@<host>:<port>)", spec);
    return -1;
  }
  if (len >= sizeof out->bus) {
    snprintf(err, err_len, "udp:%s: bus name longer than %d characters", spec, (int)sizeof out->bus - 1);
    return -1;
  }
  memcpy(out->bus, spec, len);
  out->bus[len] = '\0';
  if (!at) {
    out->port = bus_name_port(out->bus);
    return 0;
  }
  end = at + 1 + strlen(at + 1);
  slash = strchr(at + 1, '/');
  colon = memchr(at + 1, ':', (size_t)((slash ? slash : end) - (at + 1)));
  if (!colon) { /* udp:<bus>@<port> */
    if (slash) {
      snprintf(err, err_len, "udp:%s: a listening address after '/' needs the peer as <host>:<port> before it", spec);
      return -1;
    }
    out->port = parse_port(at + 1, strlen(at + 1));
    if (out->port < 0) {
      snprintf(err, err_len, "udp:%s: port after '@' must be 1024..65535 (or <host>:<port>), got '%s'", spec, at + 1);
      return -1;
    }
    return 0;
  }
  if (copy_host(at + 1, (size_t)(colon - at - 1), out->peer_host, sizeof out->peer_host) != 0) {
    snprintf(err, err_len, "udp:%s: bad peer host '%.*s' (an IPv4 address or a host name)", spec, (int)(colon - at - 1), at + 1);
    return -1;
  }
  out->port = parse_port(colon + 1, (size_t)((slash ? slash : end) - colon - 1));
  if (out->port < 0) {
    snprintf(err, err_len, "udp:%s: peer port must be 1024..65535, got '%.*s'", spec, (int)((slash ? slash : end) - colon - 1), colon + 1);
    return -1;
  }
  strcpy(out->bind_host, "0.0.0.0");
  out->bind_port = out->port;
  if (slash) {
    const char* bcolon = strchr(slash + 1, ':');
    const char* hend = bcolon ? bcolon : end;
    if (copy_host(slash + 1, (size_t)(hend - slash - 1), out->bind_host, sizeof out->bind_host) != 0) {
      snprintf(err, err_len, "udp:%s: bad listening address '%.*s' after '/' (an IPv4 address or a host name)", spec, (int)(hend - slash - 1), slash + 1);
      return -1;
    }
    if (bcolon) {
      out->bind_port = parse_port(bcolon + 1, strlen(bcolon + 1));
      if (out->bind_port < 0) {
        snprintf(err, err_len, "udp:%s: listening port must be 1024..65535, got '%s'", spec, bcolon + 1);
        return -1;
      }
    }
  }
  return 0;
}

int can_udp_address_plus(const char* address, int k, char* out, size_t out_len, char* err, size_t err_len) {
  can_udp_spec s;
  size_t d;
  int n;
  if (address == NULL || strncmp(address, "udp:", 4) != 0) {
    snprintf(err, err_len, "%s: <host>:<port> after '@' is for udp: buses", address ? address : "(null)");
    return -1;
  }
  if (can_udp_parse(address + 4, &s, err, err_len) != 0) return -1;
  if (!s.peer_host[0]) {
    snprintf(err, err_len, "%s: not the udp:<bus>@<host>:<port> form", address);
    return -1;
  }
  d = strlen(s.bus);
  while (d > 0 && isdigit((unsigned char)s.bus[d - 1])) --d;
  if (d == strlen(s.bus) || d == 0) {
    snprintf(err, err_len, "%s: give a first bus ending in a number (udp:can0@<host>:<port> -> can0, can1, ...)", address);
    return -1;
  }
  if (s.port + k > 65535 || s.bind_port + k > 65535) {
    snprintf(err, err_len, "%s: bus %d's port passes 65535", address, k);
    return -1;
  }
  n = snprintf(out, out_len, "udp:%.*s%d@%s:%d", (int)d, s.bus, atoi(s.bus + d) + k, s.peer_host, s.port + k);
  if (n > 0 && (size_t)n < out_len && strchr(strchr(address, '@'), '/'))
    n += snprintf(out + n, out_len - (size_t)n, "/%s:%d", s.bind_host, s.bind_port + k);
  if (n < 0 || (size_t)n >= out_len) {
    snprintf(err, err_len, "%s: address too long", address);
    return -1;
  }
  return 0;
}

/* An IPv4 address for host (numeric or a name).  Returns 0, or -1 with err. */
static int resolve_ipv4(const char* address, const char* what, const char* host, struct in_addr* out, char* err, size_t err_len) {
  struct addrinfo hints, *res = NULL;
  int rc;
  if (inet_pton(AF_INET, host, out) == 1) return 0;
  memset(&hints, 0, sizeof hints);
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  rc = getaddrinfo(host, NULL, &hints, &res);
  if (rc != 0 || res == NULL) {
    snprintf(err, err_len, "%s: cannot resolve the %s '%s': %s", address, what, host, rc ? gai_strerror(rc) : "no address");
    if (res) freeaddrinfo(res);
    return -1;
  }
  *out = ((const struct sockaddr_in*)res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return 0;
}

static int udp_send(can_transport* t, const struct can_frame* f) {
  can_udp* u = (can_udp*)t->impl;
  struct sockaddr_in to = u->group;
  const int fd = u->unicast ? t->fd : u->tx_fd;
  if (u->unicast) to = u->peer;
  else to.sin_addr.s_addr = htonl(ntohl(u->group.sin_addr.s_addr) + (uint32_t)frame_lane(f->can_id));
  for (;;) {
    ssize_t n = sendto(fd, f, sizeof *f, 0, (const struct sockaddr*)&to, sizeof to);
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
    if (!u->unicast && !t->opt.receive_own && ntohs(from.sin_port) == u->tx_port &&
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

/* The receive buffer the options ask for: SO_RCVBUFFORCE (root) past the system's limit, else SO_RCVBUF. */
static void set_rcvbuf(can_transport* t) {
  if (t->opt.rcvbuf_bytes > 0) {
    int size = t->opt.rcvbuf_bytes;
    if (setsockopt(t->fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) < 0)
      (void)setsockopt(t->fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  }
}

/* The point-to-point form: one socket bound to the listening address, sending to the peer. */
static int udp_open_unicast(can_transport* t, const can_udp_spec* sp, char* err, size_t err_len) {
  can_udp* u;
  struct sockaddr_in addr;
  struct in_addr peer, bind_addr;
  if (resolve_ipv4(t->address, "peer host", sp->peer_host, &peer, err, err_len) != 0 ||
      resolve_ipv4(t->address, "listening address", sp->bind_host, &bind_addr, err, err_len) != 0)
    return -1;
  if (IN_MULTICAST(ntohl(peer.s_addr))) {
    snprintf(err, err_len, "%s: peer host '%s' is a multicast group; give the peer's unicast address", t->address, sp->peer_host);
    return -1;
  }
  if (sp->bind_port == sp->port &&
      (peer.s_addr == bind_addr.s_addr ||
       (bind_addr.s_addr == htonl(INADDR_ANY) && (ntohl(peer.s_addr) >> 24) == 127))) {
    snprintf(err, err_len, "%s: the peer %s:%d is this endpoint's own listening address; on one host give "
             "each side its own port, e.g. udp:%s@%s:%d/%s:%d", t->address, sp->peer_host, sp->port, sp->bus,
             sp->peer_host, sp->port, sp->peer_host, sp->port + 1);
    return -1;
  }
  u = (can_udp*)calloc(1, sizeof *u);
  if (u == NULL) {
    snprintf(err, err_len, "%s: out of memory", t->address);
    return -1;
  }
  u->tx_fd = -1;
  u->unicast = 1;
  u->peer.sin_family = AF_INET;
  u->peer.sin_addr = peer;
  u->peer.sin_port = htons((uint16_t)sp->port);
  t->impl = u;
  t->ops = &k_udp_ops;
  t->fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (t->fd < 0) {
    snprintf(err, err_len, "%s: socket: %s", t->address, strerror(errno));
    udp_close(t);
    return -1;
  }
  memset(&addr, 0, sizeof addr);
  addr.sin_family = AF_INET;
  addr.sin_addr = bind_addr;
  addr.sin_port = htons((uint16_t)sp->bind_port);
  if (bind(t->fd, (struct sockaddr*)&addr, sizeof addr) < 0) {
    snprintf(err, err_len, "%s: listening on %s:%d: %s", t->address, sp->bind_host, sp->bind_port, strerror(errno));
    udp_close(t);
    return -1;
  }
  set_rcvbuf(t);
  return 0;
}

int can_udp_open(can_transport* t, const char* spec, char* err, size_t err_len) {
  can_udp_spec sp;
  const char* bus = sp.bus;
  int port;
  int one = 1, ttl = 0, zero = 0, lane, i;
  int joined[CAN_UDP_LANES + 1] = {0};
  unsigned char loop = 1;
  struct sockaddr_in addr;
  struct ip_mreq mreq;
  struct in_addr lo;
  socklen_t len = sizeof addr;
  can_udp* u;
  if (can_udp_parse(spec, &sp, err, err_len) != 0) return -1;
  if (sp.peer_host[0]) return udp_open_unicast(t, &sp, err, err_len);
  port = sp.port;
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
  inet_pton(AF_INET, CAN_UDP_GROUP_BASE, &u->group.sin_addr);
  memset(&addr, 0, sizeof addr);
  addr.sin_family = AF_INET;
  addr.sin_port = htons((uint16_t)port);
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  if (setsockopt(t->fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0 ||
      setsockopt(t->fd, IPPROTO_IP, IP_MULTICAST_ALL, &zero, sizeof zero) < 0 ||
      bind(t->fd, (struct sockaddr*)&addr, sizeof addr) < 0) {
    snprintf(err, err_len, "udp:%s: binding port %d on loopback: %s", bus, port, strerror(errno));
    udp_close(t);
    return -1;
  }
  joined[CAN_UDP_LANE_ALL] = 1;
  for (lane = 0; lane < CAN_UDP_LANES; ++lane) joined[lane] = t->opt.num_filter_ids <= 0;
  for (i = 0; i < t->opt.num_filter_ids && i < CAN_TRANSPORT_MAX_FILTERS; ++i)
    joined[frame_lane(t->opt.filter_ids[i] & CAN_SFF_MASK)] = 1;
  mreq.imr_interface = lo;
  for (lane = 0; lane <= CAN_UDP_LANES; ++lane) {
    if (!joined[lane]) continue;
    mreq.imr_multiaddr.s_addr = htonl(ntohl(u->group.sin_addr.s_addr) + (uint32_t)lane);
    if (setsockopt(t->fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) < 0) {
      snprintf(err, err_len, "udp:%s: joining lane %d of port %d on loopback: %s", bus, lane, port, strerror(errno));
      udp_close(t);
      return -1;
    }
  }
  set_rcvbuf(t);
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
