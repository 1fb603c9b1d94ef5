// cheetah-can-frame: packs and unpacks single Mini Cheetah motor frames with the project's C protocol code
// (legboard/mc_protocol.c), in the `ID#HEX` form of cansend and candump.  For poking a bus by hand and for
// checking other decoders (cantools, the DBC, scripts/can_decode.py) against the code the boards run.
//
//   cheetah-can-frame [--firmware v1|v2] [--reply-dlc 6|7] command ID P_DES V_DES KP KD T_FF   -> 001#...
//   cheetah-can-frame [...] special ID enter|exit|zero|0xNN                                   -> 001#FF..FC
//   cheetah-can-frame [...] reply ID P V T [HEADROOM_V]                                       -> 000#01...
//   cheetah-can-frame [...] decode ID#HEX                  -> "command id=1 p_des=... v_des=... kp=... kd=... t_ff=..."
//                                                             "special id=1 code=FC name=enter"
//                                                             "reply id=1 p=... v=... t=... [headroom=...]"
//                                                             "malformed id=... dlc=... why=..."
//   cheetah-can-frame [...] --batch          one such request per line on stdin, one answer line each
// Values are printed with 9 significant digits (float precision).  Exit 0; 2 on bad usage (one line on
// stderr, followed by the usage for a bad option; in --batch mode a bad line answers "error <why>" and the run goes on, exit 1 at the end).
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "legboard/mc_protocol.h"
}

namespace {

const char* const kUsage =
    "usage: cheetah-can-frame [options] REQUEST  |  cheetah-can-frame [options] --batch\n"
    "  command ID P V KP KD T   pack a motor command (position, velocity, gains, feed-forward torque)\n"
    "  special ID enter|exit|zero|0xNN  pack a special frame (motor mode on/off, zero position, any code)\n"
    "  reply ID P V T [HEADROOM]  pack a motor reply (with HEADROOM: the 7-byte form)\n"
    "  decode III#HEX           decode one frame\n"
    "  --firmware v1|v2         motor-controller firmware ranges (default v2)\n"
    "  --reply-dlc 6|7          reply frame length without HEADROOM (default 6)\n"
    "  --batch                  one request per line on stdin, one answer line each\n"
    "  -h, --help               print this help and exit\n";

// Bad options (as opposed to a bad request): the usage follows the message.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct Options {
  mc_firmware firmware = MC_FIRMWARE_V2;
  int reply_dlc = MC_REPLY_DLC;
};

float number(const std::string& s, const char* what) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  // Non-finite inputs are passed on on purpose (the packer must clamp them), but text must be a number.
  if (s.empty() || end == s.c_str() || *end != '\0') throw std::invalid_argument(std::string(what) + ": not a number: '" + s + "'");
  return static_cast<float>(v);
}

uint32_t motor_id(const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 0);
  if (s.empty() || *end != '\0' || v < 0 || v > 0x7FF) throw std::invalid_argument("id: expected 0..0x7FF, got '" + s + "'");
  return static_cast<uint32_t>(v);
}

std::string format_frame(const mc_frame& f) {
  char buf[40];
  int n = std::snprintf(buf, sizeof buf, "%03X#", static_cast<unsigned>(f.id));
  for (int i = 0; i < f.dlc; ++i) n += std::snprintf(buf + n, sizeof buf - n, "%02X", f.data[i]);
  return buf;
}

mc_frame parse_frame(const std::string& s) {
  const size_t hash = s.find('#');
  if (hash == std::string::npos || hash == 0 || hash > 3) throw std::invalid_argument("frame: expected III#HEX, got '" + s + "'");
  mc_frame f{};
  f.id = motor_id("0x" + s.substr(0, hash));
  const std::string hex = s.substr(hash + 1);
  if (hex.size() % 2 != 0 || hex.size() > 16) throw std::invalid_argument("frame: 0..8 data bytes as hex pairs, got '" + hex + "'");
  for (size_t i = 0; i < hex.size(); i += 2) {
    char* end = nullptr;
    const std::string byte = hex.substr(i, 2);
    const long b = std::strtol(byte.c_str(), &end, 16);
    if (*end != '\0' || !std::isxdigit(static_cast<unsigned char>(byte[0]))) throw std::invalid_argument("frame: bad hex '" + byte + "'");
    f.data[i / 2] = static_cast<uint8_t>(b);
  }
  f.dlc = static_cast<uint8_t>(hex.size() / 2);
  return f;
}

std::string decode(const mc_frame& f, const mc_ranges& r) {
  char buf[256];
  if (f.id == MC_ID_MASTER) {
    mc_reply rep;
    if (mc_unpack_reply(&f, &r, &rep) != 0) {
      std::snprintf(buf, sizeof buf, "malformed id=%u dlc=%u why=reply-dlc", f.id, f.dlc);
      return buf;
    }
    int n = std::snprintf(buf, sizeof buf, "reply id=%u p=%.9g v=%.9g t=%.9g", rep.motor_id, rep.p, rep.v, rep.t);
    if (rep.has_headroom) std::snprintf(buf + n, sizeof buf - n, " headroom=%.9g", rep.headroom_V);
    return buf;
  }
  if (f.dlc != MC_COMMAND_DLC) {
    std::snprintf(buf, sizeof buf, "malformed id=%u dlc=%u why=command-dlc", f.id, f.dlc);
    return buf;
  }
  const mc_special sp = mc_classify_special(&f);
  if (sp != MC_NOT_SPECIAL) {
    const char* name = sp == MC_ENTER_MOTOR ? "enter" : sp == MC_EXIT_MOTOR ? "exit" : sp == MC_SET_ZERO ? "zero" : "unknown";
    std::snprintf(buf, sizeof buf, "special id=%u code=%02X name=%s", f.id, f.data[7], name);
    return buf;
  }
  mc_command c;
  mc_unpack_command(&f, &r, &c);
  std::snprintf(buf, sizeof buf, "command id=%u p_des=%.9g v_des=%.9g kp=%.9g kd=%.9g t_ff=%.9g", f.id, c.p_des, c.v_des,
                c.kp, c.kd, c.t_ff);
  return buf;
}

std::string handle(const std::vector<std::string>& w, const Options& o) {
  mc_ranges r;
  mc_ranges_for_firmware(o.firmware, &r);
  if (w.empty()) throw std::invalid_argument("expected command, special, reply or decode");
  const std::string& what = w[0];
  mc_frame f{};
  if (what == "command") {
    if (w.size() != 7) throw std::invalid_argument("command ID P_DES V_DES KP KD T_FF");
    const mc_command c{number(w[2], "p_des"), number(w[3], "v_des"), number(w[4], "kp"), number(w[5], "kd"),
                       number(w[6], "t_ff")};
    mc_pack_command(motor_id(w[1]), &c, &r, &f);
    return format_frame(f);
  }
  if (what == "special") {
    if (w.size() != 3) throw std::invalid_argument("special ID enter|exit|zero|0xNN");
    long code;
    if (w[2] == "enter") code = MC_SPECIAL_ENTER_MOTOR;
    else if (w[2] == "exit") code = MC_SPECIAL_EXIT_MOTOR;
    else if (w[2] == "zero") code = MC_SPECIAL_SET_ZERO;
    else {
      char* end = nullptr;
      code = std::strtol(w[2].c_str(), &end, 0);
      if (w[2].empty() || *end != '\0' || code < 0 || code > 0xFF) throw std::invalid_argument("special: code enter, exit, zero or 0..0xFF");
    }
    mc_pack_special(motor_id(w[1]), static_cast<uint8_t>(code), &f);
    return format_frame(f);
  }
  if (what == "reply") {
    if (w.size() != 5 && w.size() != 6) throw std::invalid_argument("reply ID P V T [HEADROOM_V]");
    mc_reply rep{};
    const uint32_t id = motor_id(w[1]);
    if (id > 0xFF) throw std::invalid_argument("reply: the motor id is one byte");
    rep.motor_id = static_cast<uint8_t>(id);
    rep.p = number(w[2], "p");
    rep.v = number(w[3], "v");
    rep.t = number(w[4], "t");
    rep.headroom_V = w.size() == 6 ? number(w[5], "headroom") : 0.0f;
    const int dlc = w.size() == 6 ? MC_REPLY_DLC_EXT : o.reply_dlc;
    rep.has_headroom = dlc == MC_REPLY_DLC_EXT;
    mc_pack_reply(&rep, &r, dlc, &f);
    return format_frame(f);
  }
  if (what == "decode") {
    if (w.size() != 2) throw std::invalid_argument("decode ID#HEX");
    return decode(parse_frame(w[1]), r);
  }
  throw std::invalid_argument("unknown request '" + what + "': expected command, special, reply or decode");
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  bool batch = false;
  std::vector<std::string> rest;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw UsageError(a + " needs a value");
        return argv[++i];
      };
      if (a == "--firmware") {
        const std::string v = next();
        if (mc_firmware_parse(v.c_str(), &o.firmware) != 0) throw UsageError("--firmware " + v + ": expected v1 or v2");
      } else if (a == "--reply-dlc") {
        const std::string v = next();
        if (v != "6" && v != "7") throw UsageError("--reply-dlc " + v + ": expected 6 or 7");
        o.reply_dlc = v == "7" ? MC_REPLY_DLC_EXT : MC_REPLY_DLC;
      } else if (a == "--batch") {
        batch = true;
      } else if (a == "-h" || a == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (a.rfind("--", 0) == 0) {  // a single '-' starts a negative number
        throw UsageError("unknown argument '" + a + "' (see --help)");
      } else {
        rest.push_back(a);
      }
    }
    if (batch && !rest.empty()) throw UsageError("--batch reads its requests from stdin, not the command line");
    if (!batch) {
      std::puts(handle(rest, o).c_str());
      return 0;
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "cheetah-can-frame: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cheetah-can-frame: %s\n", e.what());
    return 2;
  }
  int bad = 0;
  for (std::string line; std::getline(std::cin, line);) {
    const auto w = words(line);
    if (w.empty()) continue;
    try {
      std::cout << handle(w, o) << '\n';
    } catch (const std::exception& e) {
      std::cout << "error " << e.what() << '\n';
      ++bad;
    }
  }
  std::cout.flush();
  return bad ? 1 : 0;
}
