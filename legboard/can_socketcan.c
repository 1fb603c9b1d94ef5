/* SocketCAN raw-socket backend: interface by name, kernel id filters, error frames, enlarged buffers. */
#define _DEFAULT_SOURCE
#include "legboard/can_transport_impl.h"

#include <errno.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#ifndef AF_CAN
#define AF_CAN 29
#endif
#ifndef PF_CAN
#define PF_CAN AF_CAN
#endif
#ifndef SOL_CAN_RAW
#define SOL_CAN_RAW (SOL_CAN_BASE + CAN_RAW)
#endif

static int sc_send(can_transport* t, const struct can_frame* f) {
  ssize_t n;
  for (;;) {
    n = write(t->fd, f, sizeof *f);
    if (n == (ssize_t)sizeof *f) return 0;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
      /* the interface queue is full: wait for room briefly rather than dropping the frame */
      struct pollfd p = {t->fd, POLLOUT, 0};
      if (poll(&p, 1, 10) > 0) continue;
    }
    can_transport_set_error(t, "%s: write: %s", t->address, n < 0 ? strerror(errno) : "short write");
    return -1;
  }
}

static int sc_recv(can_transport* t, struct can_frame* f, int timeout_ms) {
  const long long deadline = can_transport_deadline_ms(timeout_ms);
  for (;;) {
    struct pollfd p = {t->fd, POLLIN, 0};
    ssize_t n;
    int pr = poll(&p, 1, can_transport_remaining_ms(deadline));
    if (pr < 0) {
      if (errno == EINTR) return 0;
      can_transport_set_error(t, "%s: poll: %s", t->address, strerror(errno));
      return -1;
    }
    if (pr == 0) return 0;
    n = read(t->fd, f, sizeof *f);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) return 0;
      can_transport_set_error(t, "%s: read: %s", t->address, strerror(errno));
      return -1;
    }
    if (n != (ssize_t)sizeof *f) {
      t->stats.rx_malformed++;
      continue;
    }
    if (f->can_id & CAN_ERR_FLAG) {
      t->stats.error_frames++;
      t->stats.last_error_class = f->can_id & CAN_ERR_MASK;
      continue;
    }
    return 1;
  }
}

static void sc_close(can_transport* t) {
  if (t->fd >= 0) close(t->fd);
  t->fd = -1;
}

static const can_transport_ops k_socketcan_ops = {sc_send, sc_recv, sc_close};

int can_socketcan_open(can_transport* t, const char* ifname, char* err, size_t err_len) {
  struct sockaddr_can addr;
  struct ifreq ifr;
  struct can_filter filters[CAN_TRANSPORT_MAX_FILTERS];
  can_err_mask_t err_mask = CAN_ERR_MASK;
  int own = t->opt.receive_own ? 1 : 0;
  int i, fd;
  if (strlen(ifname) >= IFNAMSIZ) {
    snprintf(err, err_len, "socketcan:%s: interface name too long", ifname);
    return -1;
  }
  fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT)
      snprintf(err, err_len,
               "socketcan:%s: this kernel has no AF_CAN (%s); load can/can-raw or use udp:<bus>", ifname,
               strerror(errno));
    else
      snprintf(err, err_len, "socketcan:%s: socket: %s", ifname, strerror(errno));
    return -1;
  }
  memset(&ifr, 0, sizeof ifr);
  strcpy(ifr.ifr_name, ifname);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    snprintf(err, err_len, "socketcan:%s: no such CAN interface (%s)", ifname, strerror(errno));
    close(fd);
    return -1;
  }
  if (t->opt.num_filter_ids > 0) {
    for (i = 0; i < t->opt.num_filter_ids; ++i) {
      filters[i].can_id = t->opt.filter_ids[i] & CAN_SFF_MASK;
      filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   (socklen_t)(sizeof filters[0] * (size_t)t->opt.num_filter_ids)) < 0) {
      snprintf(err, err_len, "socketcan:%s: CAN_RAW_FILTER: %s", ifname, strerror(errno));
      close(fd);
      return -1;
    }
  }
  /* error frames are delivered regardless of the id filters and counted by recv */
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0 ||
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) < 0) {
    snprintf(err, err_len, "socketcan:%s: setsockopt: %s", ifname, strerror(errno));
    close(fd);
    return -1;
  }
  if (t->opt.rcvbuf_bytes > 0) {
    int size = t->opt.rcvbuf_bytes;
    /* SO_RCVBUFFORCE passes the rmem_max cap when privileged; otherwise take what SO_RCVBUF gives */
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) < 0)
      (void)setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    (void)setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  }
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, (struct sockaddr*)&addr, sizeof addr) < 0) {
    snprintf(err, err_len, "socketcan:%s: bind: %s", ifname, strerror(errno));
    close(fd);
    return -1;
  }
  t->ops = &k_socketcan_ops;
  t->fd = fd;
  return 0;
}
