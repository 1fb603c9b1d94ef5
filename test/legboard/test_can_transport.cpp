// CAN transports: the loopback UDP bus carries struct can_frame byte-identically between processes,
// filters ids, hides a node's own frames; SocketCAN fails with one clear line where AF_CAN is missing.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <linux/can/error.h>
#include <netinet/in.h>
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

// The point-to-point form across hosts: udp:<bus>@<host>:<port>[/<bind>[:<bport>]].
TEST(CanUdpSpec, ParsesTheOldAndTheHostForms) {
  can_udp_spec s;
  char err[256] = "";
  ASSERT_EQ(can_udp_parse("can2", &s, err, sizeof err), 0) << err;
  EXPECT_STREQ(s.bus, "can2");
  EXPECT_EQ(s.port, 17602);
  EXPECT_STREQ(s.peer_host, "");
  ASSERT_EQ(can_udp_parse("bus4@17610", &s, err, sizeof err), 0) << err;
  EXPECT_STREQ(s.bus, "bus4");
  EXPECT_EQ(s.port, 17610);
  EXPECT_STREQ(s.peer_host, "");
  ASSERT_EQ(can_udp_parse("can0@10.0.0.2:17600", &s, err, sizeof err), 0) << err;
  EXPECT_STREQ(s.bus, "can0");
  EXPECT_STREQ(s.peer_host, "10.0.0.2");
  EXPECT_EQ(s.port, 17600);
  EXPECT_STREQ(s.bind_host, "0.0.0.0");
  EXPECT_EQ(s.bind_port, 17600);
  ASSERT_EQ(can_udp_parse("can1@robot-host.local:17601/10.0.0.1", &s, err, sizeof err), 0) << err;
  EXPECT_STREQ(s.peer_host, "robot-host.local");
  EXPECT_STREQ(s.bind_host, "10.0.0.1");
  EXPECT_EQ(s.bind_port, 17601);
  ASSERT_EQ(can_udp_parse("can1@127.0.0.1:20001/127.0.0.1:20002", &s, err, sizeof err), 0) << err;
  EXPECT_STREQ(s.bind_host, "127.0.0.1");
  EXPECT_EQ(s.port, 20001);
  EXPECT_EQ(s.bind_port, 20002);
}

TEST(CanUdpSpec, BadSpecsNameTheBadPart) {
  struct Case {
    const char* spec;
    const char* names;
  } cases[] = {
      {"", "empty bus name"},
      {"@17600", "empty bus name"},
      {"x@80", "port after '@'"},
      {"x@abc", "got 'abc'"},
      {"x@17600/127.0.0.1", "needs the peer"},
      {"x@:17600", "bad peer host ''"},
      {"x@bad_host:17600", "bad peer host 'bad_host'"},
      {"x@10.0.0.2:", "peer port must be 1024..65535, got ''"},
      {"x@10.0.0.2:99999", "peer port must be 1024..65535, got '99999'"},
      {"x@10.0.0.2:17600x", "got '17600x'"},
      {"x@10.0.0.2:17600/", "bad listening address ''"},
      {"x@10.0.0.2:17600/a b", "bad listening address 'a b'"},
      {"x@10.0.0.2:17600/10.0.0.1:80", "listening port must be 1024..65535, got '80'"},
      {"x@10.0.0.2:17600/10.0.0.1:", "listening port"},
  };
  for (const Case& c : cases) {
    can_udp_spec s;
    char err[256] = "";
    EXPECT_EQ(can_udp_parse(c.spec, &s, err, sizeof err), -1) << c.spec;
    EXPECT_NE(std::string(err).find(c.names), std::string::npos) << c.spec << " -> " << err;
    EXPECT_EQ(std::string(err).find('\n'), std::string::npos) << err;
    // the same line through can_transport_open, with no transport left behind
    const std::string addr = std::string("udp:") + c.spec;
    can_transport* t = nullptr;
    char err2[256] = "";
    EXPECT_EQ(can_transport_open(addr.c_str(), nullptr, &t, err2, sizeof err2), -1) << addr;
    EXPECT_EQ(t, nullptr);
  }
}

TEST(CanUdpHost, RefusesItselfAsPeerAndMulticastPeers) {
  can_transport* t = nullptr;
  char err[256] = "";
  EXPECT_EQ(can_transport_open("udp:x@127.0.0.1:20711/127.0.0.1", nullptr, &t, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("own listening address"), std::string::npos) << err;
  EXPECT_EQ(can_transport_open("udp:x@239.255.67.16:20711/127.0.0.1:20712", nullptr, &t, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("multicast"), std::string::npos) << err;
  EXPECT_EQ(t, nullptr);
}

TEST(CanUdpHost, FramesRoundTripBetweenTwoEndpointsWithExplicitHostAndPort) {
  const int base = 21000 + getpid() % 4000 * 2;
  const std::string pa = std::to_string(base), pb = std::to_string(base + 1);
  // a listens on 127.0.0.1:pa and sends to b; b listens on 127.0.0.1:pb and sends to a
  const std::string addr_a = "udp:can0@127.0.0.1:" + pb + "/127.0.0.1:" + pa;
  const std::string addr_b = "udp:can0@127.0.0.1:" + pa + "/127.0.0.1:" + pb;
  can_transport_options host, board;
  can_transport_options_default(&host);
  can_transport_options_default(&board);
  host.filter_ids[0] = MC_ID_MASTER;  // replies only, as the controller
  host.num_filter_ids = 1;
  can_transport* a = open_or_die(addr_a.c_str(), &host);
  can_transport* b = open_or_die(addr_b.c_str(), &board);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_GE(can_transport_fd(a), 0);
  struct can_frame f;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    struct can_frame cmd = pattern_frame(k);
    cmd.can_id = 1 + k % 3;
    ASSERT_EQ(can_transport_send(a, &cmd), 0) << can_transport_last_error(a);
    ASSERT_EQ(can_transport_recv(b, &f, 2000), 1) << "frame " << k;
    EXPECT_EQ(std::memcmp(&f, &cmd, sizeof f), 0) << "frame " << k;
    struct can_frame reply = cmd;
    reply.can_id = MC_ID_MASTER;
    ASSERT_EQ(can_transport_send(b, &reply), 0) << can_transport_last_error(b);
    struct can_frame other = cmd;  // not a reply: the host's filter drops it
    ASSERT_EQ(can_transport_send(b, &other), 0);
    ASSERT_EQ(can_transport_recv(a, &f, 2000), 1) << "reply " << k;
    EXPECT_EQ(std::memcmp(&f, &reply, sizeof f), 0) << "reply " << k;
  }
  // nobody hears its own frames; a wrong-sized datagram is counted, not delivered
  EXPECT_EQ(can_transport_recv(a, &f, 50), 0);
  EXPECT_EQ(can_transport_recv(b, &f, 50), 0);
  const int raw = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  struct sockaddr_in to;
  std::memset(&to, 0, sizeof to);
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(base + 1));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const char junk[5] = "junk";
  ASSERT_EQ(sendto(raw, junk, sizeof junk, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to), 5);
  close(raw);
  EXPECT_EQ(can_transport_recv(b, &f, 200), 0);
  can_transport_stats sa, sb;
  can_transport_get_stats(a, &sa);
  can_transport_get_stats(b, &sb);
  EXPECT_EQ(sa.rx_frames, static_cast<uint64_t>(n));
  EXPECT_EQ(sa.rx_filtered, static_cast<uint64_t>(n));
  EXPECT_EQ(sb.rx_frames, static_cast<uint64_t>(n));
  EXPECT_EQ(sb.rx_malformed, 1u);
  // the old form still opens a loopback bus next to it
  can_transport* old = open_or_die(("udp:can0@" + std::to_string(base + 2)).c_str(), &board);
  EXPECT_NE(old, nullptr);
  can_transport_close(old);
  can_transport_close(a);
  can_transport_close(b);
}

TEST(CanUdpSpec, ConsecutiveHostBusesCountUp) {
  char a[160], err[256] = "";
  ASSERT_EQ(can_udp_address_plus("udp:can0@10.0.0.2:17600", 3, a, sizeof a, err, sizeof err), 0) << err;
  EXPECT_STREQ(a, "udp:can3@10.0.0.2:17603");
  ASSERT_EQ(can_udp_address_plus("udp:bus8@h1:20000/10.0.0.1", 1, a, sizeof a, err, sizeof err), 0) << err;
  EXPECT_STREQ(a, "udp:bus9@h1:20001/10.0.0.1:20001");
  ASSERT_EQ(can_udp_address_plus("udp:can0@127.0.0.1:20000/127.0.0.1:20100", 2, a, sizeof a, err, sizeof err), 0) << err;
  EXPECT_STREQ(a, "udp:can2@127.0.0.1:20002/127.0.0.1:20102");
  EXPECT_EQ(can_udp_address_plus("udp:can@10.0.0.2:17600", 1, a, sizeof a, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("ending in a number"), std::string::npos) << err;
  EXPECT_EQ(can_udp_address_plus("udp:can0@10.0.0.2:65535", 1, a, sizeof a, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("65535"), std::string::npos) << err;
  EXPECT_EQ(can_udp_address_plus("udp:can0@17600", 1, a, sizeof a, err, sizeof err), -1);
  EXPECT_EQ(can_udp_address_plus("socketcan:can0", 1, a, sizeof a, err, sizeof err), -1);
}
