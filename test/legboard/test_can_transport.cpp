// CAN transports: the loopback UDP bus carries struct can_frame byte-identically between processes,
// filters ids, hides a node's own frames; SocketCAN fails with one clear line where AF_CAN is missing.
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <string>

extern "C" {
#include "legboard/can_transport.h"
}

namespace {

struct can_frame pattern_frame(int k) {
  struct can_frame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = static_cast<canid_t>((k * 37) & CAN_SFF_MASK);
  f.can_dlc = static_cast<uint8_t>(k % 9);
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<uint8_t>(k * 13 + i * 71);
  return f;
}

can_transport* open_or_die(const char* addr, const can_transport_options* opt) {
  can_transport* t = nullptr;
  char err[256] = "";
  EXPECT_EQ(can_transport_open(addr, opt, &t, err, sizeof err), 0) << err;
  return t;
}

TEST(CanUdp, CarriesFramesBetweenProcessesByteIdentically) {
  const char* addr = "udp:legtest@17951";
  can_transport_options opt;
  can_transport_options_default(&opt);
  can_transport* parent = open_or_die(addr, &opt);
  ASSERT_NE(parent, nullptr);
  const int n = 300;
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // child: echo every frame back with the id + 1 (its own sends must not come back to it)
    can_transport* t = nullptr;
    char err[256];
    if (can_transport_open(addr, &opt, &t, err, sizeof err) != 0) _exit(2);
    if (write(ready[1], "r", 1) != 1) _exit(3);
    int got = 0;
    struct can_frame f;
    while (got < n) {
      const int rc = can_transport_recv(t, &f, 3000);
      if (rc != 1) _exit(4);
      const struct can_frame want = pattern_frame(got);
      if (std::memcmp(&f, &want, sizeof f) != 0) _exit(5);
      f.can_id = (f.can_id + 1) & CAN_SFF_MASK;
      if (can_transport_send(t, &f) != 0) _exit(6);
      ++got;
    }
    can_transport_close(t);
    _exit(0);
  }
  char c;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  for (int k = 0; k < n; ++k) {
    const struct can_frame out = pattern_frame(k);
    ASSERT_EQ(can_transport_send(parent, &out), 0);
    struct can_frame in;
    ASSERT_EQ(can_transport_recv(parent, &in, 3000), 1) << "frame " << k;
    struct can_frame want = out;
    want.can_id = (want.can_id + 1) & CAN_SFF_MASK;
    ASSERT_EQ(std::memcmp(&in, &want, sizeof in), 0) << "frame " << k << " differs";
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  can_transport_stats st;
  can_transport_get_stats(parent, &st);
  EXPECT_EQ(st.tx_frames, static_cast<uint64_t>(n));
  EXPECT_EQ(st.rx_frames, static_cast<uint64_t>(n));
  can_transport_close(parent);
  close(ready[0]);
  close(ready[1]);
}

TEST(CanUdp, IdFiltersAndMalformedDatagrams) {
  can_transport_options all;
  can_transport_options_default(&all);
  can_transport_options only2 = all;
  only2.filter_ids[0] = 2;
  only2.num_filter_ids = 1;
  can_transport* a = open_or_die("udp:filt@17952", &all);
  can_transport* b = open_or_die("udp:filt@17952", &only2);
  ASSERT_TRUE(a && b);
  // ids 1 and 3 travel on other lanes (the kernel keeps them from b); 18 shares id 2's lane (18 % 16).
  for (int id : {1, 2, 3, 18}) {
    struct can_frame f = pattern_frame(id);
    f.can_id = static_cast<canid_t>(id);
    ASSERT_EQ(can_transport_send(a, &f), 0);
  }
  struct can_frame in;
  ASSERT_EQ(can_transport_recv(b, &in, 1000), 1);
  EXPECT_EQ(in.can_id, 2u);
  EXPECT_EQ(can_transport_recv(b, &in, 50), 0);
  EXPECT_EQ(can_transport_recv(a, &in, 50), 0) << "a node does not hear its own frames";
  can_transport_stats st;
  can_transport_get_stats(b, &st);
  EXPECT_EQ(st.rx_filtered, 1u) << "only the id sharing the lane reaches the user-space filter";
  // An error frame reaches every endpoint, whatever its filter.
  struct can_frame e = pattern_frame(9);
  e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  e.can_dlc = 8;
  ASSERT_EQ(can_transport_send(a, &e), 0);
  EXPECT_EQ(can_transport_recv(b, &in, 200), 0);
  can_transport_get_stats(b, &st);
  EXPECT_EQ(st.error_frames, 1u);
  can_transport_close(a);
  can_transport_close(b);
}

TEST(CanUdp, BusNamesMapToPorts) {
  can_transport_options opt;
  can_transport_options_default(&opt);
  can_transport* a = open_or_die("udp:can3", &opt);
  can_transport* b = open_or_die("udp:can3", &opt);
  can_transport* c = open_or_die("udp:can2", &opt);
  struct can_frame f = pattern_frame(5), in;
  ASSERT_EQ(can_transport_send(a, &f), 0);
  ASSERT_EQ(can_transport_recv(b, &in, 1000), 1);
  EXPECT_EQ(std::memcmp(&in, &f, sizeof f), 0);
  EXPECT_EQ(can_transport_recv(c, &in, 50), 0) << "another bus hears nothing";
  can_transport_close(a);
  can_transport_close(b);
  can_transport_close(c);
}

TEST(CanTransport, BadAddressesGiveOneClearLine) {
  can_transport* t = nullptr;
  char err[256];
  EXPECT_EQ(can_transport_open("can0", nullptr, &t, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("expected socketcan"), std::string::npos) << err;
  EXPECT_EQ(can_transport_open("serial:/dev/ttyS0", nullptr, &t, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("unknown CAN transport"), std::string::npos) << err;
  EXPECT_EQ(can_transport_open("mem:x", nullptr, &t, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("hub"), std::string::npos) << err;
  EXPECT_EQ(can_transport_open("udp:x@80", nullptr, &t, err, sizeof err), -1);
  EXPECT_EQ(t, nullptr);
  EXPECT_EQ(std::string(err).find('\n'), std::string::npos);
}

TEST(CanSocketcan, MissingAfCanOrInterfaceIsOneClearLine) {
  can_transport* t = nullptr;
  char err[256] = "";
  const int probe = socket(AF_CAN, SOCK_RAW, CAN_RAW);
  const bool have_af_can = probe >= 0;
  if (probe >= 0) close(probe);
  ASSERT_EQ(can_transport_open("socketcan:nosuchcan9", nullptr, &t, err, sizeof err), -1);
  const std::string e(err);
  EXPECT_EQ(e.find('\n'), std::string::npos);
  if (have_af_can)
    EXPECT_NE(e.find("no such CAN interface"), std::string::npos) << e;
  else
    EXPECT_NE(e.find("no AF_CAN"), std::string::npos) << e;
}

TEST(CanMem, QueuesOverflowAndFilters) {
  can_mem_hub* hub = can_mem_hub_create(1, 3, 4);
  can_transport_options opt;
  can_transport_options_default(&opt);
  opt.mem_hub = hub;
  can_transport* a = open_or_die("mem:x", &opt);
  can_transport* b = open_or_die("mem:x", &opt);
  for (int k = 0; k < 6; ++k) {
    const struct can_frame f = pattern_frame(k);
    ASSERT_EQ(can_transport_send(a, &f), 0);
  }
  struct can_frame in;
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(can_transport_recv(b, &in, 0), 1);
    const struct can_frame want = pattern_frame(k);
    EXPECT_EQ(std::memcmp(&in, &want, sizeof in), 0);
  }
  EXPECT_EQ(can_transport_recv(b, &in, 0), 0);
  EXPECT_EQ(can_transport_recv(a, &in, 0), 0);
  can_transport_stats st;
  can_transport_get_stats(b, &st);
  EXPECT_EQ(st.rx_overflow, 2u);
  can_transport_close(a);
  can_transport_close(b);
  can_mem_hub_destroy(hub);
}

}  // namespace
