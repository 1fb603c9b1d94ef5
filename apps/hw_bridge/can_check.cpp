// Conformance check of the motors on one bus (see can_check.h).
#include "apps/hw_bridge/can_check.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace cheetah::hw {

namespace {

// Repeats of a sweep command while the board's feed-forward filter settles.  Every repeat also feeds the
// watchdog, so a loaded machine whose sleeps stretch still reaches a settled reply within a few repeats.
constexpr int kSettleAttempts = 50;

void sleep_ms(int ms) {
  struct timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  while (nanosleep(&ts, &ts) != 0) {
  }
}

double wall_now_s() {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

class Checker {
 public:
  Checker(can_transport* bus, const CanCheckOptions& opt, std::FILE* out) : bus_(bus), opt_(opt), out_(out) {}

  // A motor keeps the last command it received at rest and applies it in motor mode, so the check starts
  // and ends with a zero command at rest.
  int run() {
    check("zero_command_at_rest", [&] { return zero_all(); });
    check("enter_motor_mode", [&] { return special_all(MC_SPECIAL_ENTER_MOTOR); });
    check("shaft_state", [&] { return read_shaft(); });
    check("command_sweep", [&] { return sweep(); });
    check("other_ids_ignored", [&] { return others_ignored(); });
    check("watchdog_zeroes_command", [&] { return watchdog(); });
    check("exit_motor_mode", [&] { return special_all(MC_SPECIAL_EXIT_MOTOR); });
    check("rest_applies_no_command", [&] { return rest_ignores(); });
    check("every_frame_answered_at_rest", [&] { return odd_frames_answered(); });
    check("zero_command_at_rest", [&] { return zero_all(); });
    std::fprintf(out_, "%d checks, %d failed\n", checks_, failures_);
    return failures_;
  }

 private:
  template <class F>
  void check(const char* name, F&& f) {
    why_.clear();
    ++checks_;
    const bool ok = f();
    if (ok) {
      std::fprintf(out_, "PASS %s\n", name);
    } else {
      ++failures_;
      std::fprintf(out_, "FAIL %s: %s\n", name, why_.c_str());
    }
    std::fflush(out_);
  }

  bool fail(const std::string& why) {
    if (why_.empty()) why_ = why;
    return false;
  }

  bool send(const mc_frame& f) {
    struct can_frame cf;
    can_frame_from_mc(&f, &cf);
    if (can_transport_send(bus_, &cf) != 0) return fail(std::string("send: ") + can_transport_last_error(bus_));
    if (opt_.log) write_candump_line(opt_.log, wall_now_s(), opt_.log_interface, cf);
    return true;
  }

  // Next frame on the bus (any id), or false on timeout.
  bool next(mc_frame* f, int timeout_ms) {
    struct can_frame cf;
    const int rc = can_transport_recv(bus_, &cf, timeout_ms);
    if (rc < 0) return fail(std::string("receive: ") + can_transport_last_error(bus_));
    if (rc == 0) return false;
    if (opt_.log) write_candump_line(opt_.log, wall_now_s(), opt_.log_interface, cf);
    can_frame_to_mc(&cf, f);
    return true;
  }

  // Exactly one reply from motor `id`, of the right length.
  bool reply_from(uint32_t id, mc_reply* rep) {
    mc_frame f;
    if (!next(&f, opt_.timeout_ms)) return fail("no reply from motor " + std::to_string(id));
    if (f.id != MC_ID_MASTER) return fail("frame with id " + std::to_string(f.id) + " where a reply was due");
    if (f.dlc != opt_.reply_dlc)
      return fail("reply DLC " + std::to_string(f.dlc) + ", expected " + std::to_string(opt_.reply_dlc));
    if (f.data[0] != id) return fail("reply names motor " + std::to_string(f.data[0]) + ", expected " + std::to_string(id));
    if (mc_unpack_reply(&f, &r(id), rep) != 0) return fail("undecodable reply");
    return true;
  }

  const mc_ranges& r(uint32_t id) const { return opt_.ranges[id - 1]; }

  bool no_frame(int timeout_ms, const char* what) {
    mc_frame f;
    if (next(&f, timeout_ms)) return fail(std::string("unexpected frame (id ") + std::to_string(f.id) + ") after " + what);
    return why_.empty();
  }

  bool special_all(uint8_t code) {
    for (uint32_t id = 1; id <= 3; ++id) {
      mc_frame f;
      mc_pack_special(id, code, &f);
      mc_reply rep;
      if (!send(f) || !reply_from(id, &rep)) return false;
    }
    return true;
  }

  bool read_shaft() {
    for (uint32_t id = 1; id <= 3; ++id) {
      mc_frame f;
      mc_pack_special(id, MC_SPECIAL_SET_ZERO, &f);  // ignored in motor mode, but answered
      mc_reply rep;
      if (!send(f) || !reply_from(id, &rep)) return false;
      p0_[id - 1] = rep.p;
      v0_[id - 1] = rep.v;
      if (std::fabs(rep.t) > tq(id)) return fail("motor " + std::to_string(id) + " applies torque with no command");
    }
    return true;
  }

  bool zero_all() {
    const mc_command zero{0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    for (uint32_t id = 1; id <= 3; ++id) {
      mc_frame f;
      mc_pack_command(id, &zero, &r(id), &f);
      mc_reply rep;
      if (!send(f) || !reply_from(id, &rep)) return false;
    }
    return true;
  }

  double tq(uint32_t id) const { return mc_quantum(r(id).t_min, r(id).t_max, MC_T_BITS); }

  // Deterministic sweep: small gains in range, saturating gains and clamped (out-of-range) values; gentle:
  // at most gentle_torque_Nm around the present position p0.
  mc_command sweep_command(int k, const mc_ranges& rr, double p0) const {
    const double s = std::sin(1.7 * k + 0.3), c = std::cos(0.9 * k + 1.1);
    mc_command m;
    if (opt_.gentle_torque_Nm > 0.0) {
      const double T = opt_.gentle_torque_Nm;
      switch (k % 3) {
        case 0:  // stiffness around the present position: |kp (p_des - p0)| <= T / 4, |t_ff| <= T / 4
          return mc_command{static_cast<float>(p0 + 0.1 * s), 0.0f, static_cast<float>(2.5 * T * std::fabs(s)),
                            static_cast<float>(0.02 * T), static_cast<float>(0.25 * T * c)};
        case 1:  // feed-forward
          return mc_command{0.0f, 0.0f, 0.0f, 0.0f, static_cast<float>(0.9 * T * s)};
        default:  // damping towards +-0.5 rad/s
          return mc_command{0.0f, static_cast<float>(0.5 * c), 0.0f, static_cast<float>(0.2 * T * (1 + s) / 2), 0.0f};
      }
    }
    switch (k % 4) {
      case 0:  // moderate impedance around the still shaft
        m = mc_command{static_cast<float>(0.5 * s), static_cast<float>(2.0 * c), static_cast<float>(5.0 + 4.0 * (1 + s)),
                       static_cast<float>(0.2 + 0.1 * (1 + c)), static_cast<float>(3.0 * c)};
        break;
      case 1:  // pure feed-forward over the whole torque range
        m = mc_command{0.0f, 0.0f, 0.0f, 0.0f, static_cast<float>(rr.t_max * s)};
        break;
      case 2:  // velocity damping
        m = mc_command{0.0f, static_cast<float>(rr.v_max * 0.2 * c), 0.0f, static_cast<float>(2.5 * (1 + s)), 0.0f};
        break;
      default:  // beyond every range: the motor must clamp at its torque limit
        m = mc_command{static_cast<float>(40.0 * (s >= 0 ? 1 : -1)), static_cast<float>(200.0 * c), 900.0f, 9.0f,
                       static_cast<float>(50.0 * s)};
        break;
    }
    return m;
  }

  bool sweep() {
    int checked = 0;
    for (int k = 0; k < opt_.sweep_per_motor; ++k) {
      for (uint32_t id = 1; id <= 3; ++id) {
        const int j = static_cast<int>(id) - 1;
        const mc_ranges& rr = r(id);
        const mc_command want = sweep_command(k + 7 * j, rr, p0_[j]);
        mc_frame f;
        mc_pack_command(id, &want, &rr, &f);
        mc_command sent;
        mc_unpack_command(&f, &rr, &sent);  // what the motor sees after quantization and clamping
        const bool gentle = opt_.gentle_torque_Nm > 0.0;
        const double lim = std::min(opt_.torque_limit_frame[j], static_cast<double>(rr.t_max));
        // The law on a shaft state: still shafts p0, v0; gentle: the state the reply reports (the torque of
        // the motor's last tick, on a state up to a tick older: kp |v| dt of slack).
        auto law = [&](double p, double v) {
          return std::clamp(sent.kp * (sent.p_des - p) + sent.kd * (sent.v_des - v) + sent.t_ff, -lim, lim);
        };
        auto tolerance = [&](double v) {
          return 2.0 * tq(id) + sent.kp * mc_quantum(rr.p_min, rr.p_max, MC_P_BITS) +
                 sent.kd * mc_quantum(rr.v_min, rr.v_max, MC_V_BITS) + 1e-4 * std::fabs(sent.t_ff) +
                 (gentle ? sent.kp * std::fabs(v) * 0.002 + 0.02 * opt_.gentle_torque_Nm : 0.0);
        };
        double tau = law(p0_[j], v0_[j]), tol = tolerance(0.0);
        // The reply carries the torque of the motor's last control tick.  Repeat the command every settle
        // time (well inside the watchdog time) until the torque has settled on it.
        mc_reply rep;
        if (!send(f) || !reply_from(id, &rep)) return false;
        bool match = false;
        for (int attempt = 0; attempt < kSettleAttempts && !match; ++attempt) {
          sleep_ms(opt_.settle_ms);
          if (!send(f) || !reply_from(id, &rep)) return false;
          if (gentle) {
            tau = law(rep.p, rep.v);
            tol = tolerance(rep.v);
          }
          match = std::fabs(rep.t - tau) <= tol;
        }
        if (!match) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "motor %u sweep %d: torque %.4f, expected %.4f +- %.4f", id, k, rep.t, tau, tol);
          return fail(buf + torque_range_probe(id));
        }
        if (!gentle && (std::fabs(rep.p - p0_[j]) > mc_quantum(rr.p_min, rr.p_max, MC_P_BITS) ||
                        std::fabs(rep.v - v0_[j]) > mc_quantum(rr.v_min, rr.v_max, MC_V_BITS)))
          return fail("motor " + std::to_string(id) + " position/velocity moved during the sweep");
        ++checked;
      }
    }
    std::fprintf(out_, "# %d sweep replies checked\n", checked);
    return true;
  }

  bool others_ignored() {
    const mc_command c{0.0f, 0.0f, 1.0f, 0.1f, 0.0f};
    for (uint32_t id : {0u, 4u, 5u, 0x7Fu}) {
      mc_frame f;
      mc_pack_command(id, &c, &r(1), &f);
      if (!send(f)) return false;
    }
    return no_frame(opt_.timeout_ms / 2, "frames for other ids");
  }

  // A pure damping command whose law asks 40 % of the configured torque range (inside the clamp): the
  // firmware scales the reply's torque by its own range, so the ratio of the law to the reply gives that
  // range.  Damping alone because a feed-forward term is unpacked with the same wrong range and cancels out.
  std::string torque_range_probe(uint32_t id) {
    const mc_ranges& rr = r(id);
    const double law = opt_.gentle_torque_Nm > 0.0 ? std::min(0.4 * rr.t_max, opt_.gentle_torque_Nm) : 0.4 * rr.t_max;
    const double kd = opt_.gentle_torque_Nm > 0.0 ? std::min(0.5 * rr.kd_max, law) : 0.5 * rr.kd_max;
    const int j = static_cast<int>(id) - 1;
    const mc_command probe{0.0f, static_cast<float>(v0_[j] + law / kd), 0.0f, static_cast<float>(kd), 0.0f};
    mc_frame f;
    mc_pack_command(id, &probe, &rr, &f);
    mc_command sent;
    mc_unpack_command(&f, &rr, &sent);
    double expect = sent.kd * (sent.v_des - v0_[j]);
    mc_reply rep{};
    for (int attempt = 0; attempt < (opt_.gentle_torque_Nm > 0.0 ? 2 : 5); ++attempt) {
      if (!send(f) || !reply_from(id, &rep)) return "";
      sleep_ms(opt_.settle_ms);
    }
    if (opt_.gentle_torque_Nm > 0.0) expect = sent.kd * (sent.v_des - rep.v);  // the shaft speeds up under it
    char buf[260];
    if (!(std::fabs(rep.t) > 10.0 * tq(id))) {
      std::snprintf(buf, sizeof buf, "; a damping probe asking %.2f N m got %.3f N m", expect, rep.t);
      return buf;
    }
    const double ratio = expect / rep.t;
    if (std::fabs(ratio - 1.0) < 0.02) return "";
    std::snprintf(buf, sizeof buf,
                  "; a damping probe's reply torque is %.3f x its law: the motor's torque range looks like +-%.1f N m, "
                  "configured +-%.1f (I_MAX KT GR in the actuator file)",
                  1.0 / ratio, rr.t_max * ratio, rr.t_max);
    return buf;
  }

  // The firmware answers every frame to its id: a short frame and seven FF bytes with another last byte are
  // ordinary commands to it.  Sent at rest only (in motor mode they would act), and followed by a zero
  // command so nothing stays latched.
  bool odd_frames_answered() {
    const mc_command c{0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    mc_frame f;
    mc_reply rep;
    mc_pack_command(1, &c, &r(1), &f);
    f.dlc = 4;
    if (!send(f) || !reply_from(1, &rep)) return fail(why_ + " (a 4-byte frame at rest)");
    mc_pack_special(2, 0xA0, &f);
    if (!send(f) || !reply_from(2, &rep)) return fail(why_ + " (FF x7 A0 at rest)");
    if (std::fabs(rep.t) > tq(2)) return fail("motor 2 acts at rest");
    return no_frame(opt_.timeout_ms / 2, "the replies to those frames");
  }

  // A feed-forward torque the check can see: 5 N m, or half the gentle limit.
  float test_torque() const {
    return static_cast<float>(opt_.gentle_torque_Nm > 0.0 ? 0.5 * opt_.gentle_torque_Nm : 5.0);
  }

  bool watchdog() {
    const mc_command c{0.0f, 0.0f, 0.0f, 0.0f, test_torque()};
    mc_frame f;
    mc_reply rep;
    for (uint32_t id = 1; id <= 3; ++id) {
      mc_pack_command(id, &c, &r(id), &f);
      if (!send(f) || !reply_from(id, &rep)) return false;
    }
    sleep_ms(static_cast<int>(opt_.watchdog_wait_s * 1000));
    for (uint32_t id = 1; id <= 3; ++id) {
      mc_pack_special(id, MC_SPECIAL_SET_ZERO, &f);
      if (!send(f) || !reply_from(id, &rep)) return false;
      if (std::fabs(rep.t) > tq(id))
        return fail("motor " + std::to_string(id) + " still applies " + std::to_string(rep.t) + " N m after silence");
    }
    return true;
  }

  bool rest_ignores() {
    const mc_command c{0.0f, 0.0f, 0.0f, 0.0f, test_torque()};
    mc_frame f;
    mc_reply rep;
    for (uint32_t id = 1; id <= 3; ++id) {
      mc_pack_command(id, &c, &r(id), &f);
      if (!send(f) || !reply_from(id, &rep)) return false;
    }
    sleep_ms(opt_.settle_ms);
    for (uint32_t id = 1; id <= 3; ++id) {
      mc_pack_command(id, &c, &r(id), &f);
      if (!send(f) || !reply_from(id, &rep)) return false;
      if (std::fabs(rep.t) > tq(id)) return fail("motor " + std::to_string(id) + " acts on a command at rest");
    }
    return true;
  }

  can_transport* bus_;
  CanCheckOptions opt_;
  std::FILE* out_;
  std::array<double, 3> p0_{}, v0_{};
  std::string why_;
  int checks_ = 0, failures_ = 0;
};

}  // namespace

void write_candump_line(std::FILE* f, double wall_s, const std::string& iface, const struct can_frame& cf) {
  const long long usec = static_cast<long long>(wall_s * 1e6);
  std::fprintf(f, "(%lld.%06lld) %s %03X#", usec / 1000000, usec % 1000000, iface.c_str(),
               static_cast<unsigned>(cf.can_id & CAN_SFF_MASK));
  for (int i = 0; i < cf.can_dlc && i < 8; ++i) std::fprintf(f, "%02X", cf.data[i]);
  std::fputc('\n', f);
}

int run_can_check(can_transport* bus, const CanCheckOptions& opt, std::FILE* out) {
  return Checker(bus, opt, out).run();
}

}  // namespace cheetah::hw
