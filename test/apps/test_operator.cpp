// The operator app's logic: configuration loading, clamping, NaN refusal, script parsing and evaluation,
// message numbering, keyboard and gamepad mapping.
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "apps/operator/command_message.h"
#include "apps/operator/command_script.h"
#include "apps/operator/gamepad_input.h"
#include "apps/operator/keyboard_input.h"
#include "apps/operator/operator_config.h"
#include "apps/operator/yaml_fields.h"

using namespace cheetah;
using namespace cheetah::operator_app;

namespace {

std::string error_of_script(const std::string& text) {
    try {
        CommandScript::parse(text, "s.yaml");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

std::string write_temp(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
}

}  // namespace

TEST(OperatorConfig, ShippedFilesLoad) {
    const OperatorConfig c = load_operator_config("config/operator/limits.yaml");
    EXPECT_DOUBLE_EQ(c.vx_mps.max, 1.5);
    EXPECT_DOUBLE_EQ(c.publish_rate_hz, 50.0);
    for (const char* f : {"config/operator/demo.yaml", "config/operator/test.yaml"}) {
        const CommandScript s = CommandScript::load_file(f);
        EXPECT_GT(s.duration_s(), 5.0) << f;
        for (const ScriptEntry& e : s.entries()) {
            if (e.vx_mps) {
                EXPECT_LE(*e.vx_mps, c.vx_mps.max) << f << ":" << e.line;
            }
        }
    }
    const CommandScript demo = CommandScript::load_file("config/operator/demo.yaml");
    EXPECT_NEAR(demo.duration_s(), 30.0, 1e-12);
    EXPECT_NEAR(demo.command_at(9.0).vx_mps, 1.0, 1e-12);  // the demo reaches 1 m/s
    EXPECT_EQ(demo.command_at(29.0).mode, Mode::stand);
    const CommandScript test = CommandScript::load_file("config/operator/test.yaml");
    EXPECT_NEAR(test.command_at(5.0).vx_mps, 0.5, 1e-12);
    EXPECT_EQ(test.command_at(5.0).gait, "trot");
}

TEST(OperatorConfig, ErrorsNameFileLineAndKey) {
    const std::string nan_file = write_temp("nan_limits.yaml", "vx: {min: -1.0, max: .nan}\n");
    try {
        load_operator_config(nan_file);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(":1: key 'vx.max': NaN is not allowed"), std::string::npos) << e.what();
    }
    const std::string stray = write_temp("stray_limits.yaml", "vx: {min: -1, max: 1}\nspeed: 3\n");
    try {
        load_operator_config(stray);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(":2: key 'speed'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(load_operator_config(write_temp("inv.yaml", "vy: {min: 1, max: -1}\n")), ConfigError);
    EXPECT_THROW(load_operator_config("/nonexistent/limits.yaml"), ConfigError);
}

TEST(Clamp, ValuesBroughtIntoRangeAndNaNRefused) {
    OperatorConfig c;  // vx [-1, 1.5], vy [-0.5, 0.5], yaw [-1.5, 1.5], h [0, 0.4]
    OperatorCommand cmd;
    cmd.vx_mps = 3.0;
    cmd.vy_mps = -2.0;
    cmd.yaw_rate_radps = 0.3;
    cmd.body_height_m = 0.9;
    cmd.gait = "bound";
    bool clamped = false;
    EXPECT_EQ(clamp_command(c, &cmd, &clamped), "");
    EXPECT_TRUE(clamped);
    EXPECT_DOUBLE_EQ(cmd.vx_mps, 1.5);
    EXPECT_DOUBLE_EQ(cmd.vy_mps, -0.5);
    EXPECT_DOUBLE_EQ(cmd.yaw_rate_radps, 0.3);
    EXPECT_DOUBLE_EQ(cmd.body_height_m, 0.4);
    EXPECT_EQ(clamp_command(c, &cmd, &clamped), "");
    EXPECT_FALSE(clamped);
    cmd.body_height_m = 0.0;  // nominal stays nominal
    EXPECT_EQ(clamp_command(c, &cmd, &clamped), "");
    EXPECT_DOUBLE_EQ(cmd.body_height_m, 0.0);

    for (int field = 0; field < 4; ++field) {
        OperatorCommand bad;
        double* f[] = {&bad.vx_mps, &bad.vy_mps, &bad.yaw_rate_radps, &bad.body_height_m};
        *f[field] = std::numeric_limits<double>::quiet_NaN();
        EXPECT_NE(clamp_command(c, &bad, &clamped), "") << "field " << field;
        EXPECT_TRUE(std::isnan(*f[field])) << "a NaN must be refused, not clamped into a number";
    }
    OperatorCommand bad_gait;
    bad_gait.gait = "gallop";
    EXPECT_NE(clamp_command(c, &bad_gait, &clamped).find("gallop"), std::string::npos);
}

TEST(Script, RampsInterpolateAndValuesHold) {
    const CommandScript s = CommandScript::parse(
        "timeline:\n"
        "  - {t: 0.0, mode: stand_up}\n"
        "  - {t: 1.0, mode: locomotion, gait: trot}\n"
        "  - {t: 2.0, vx: 1.0, ramp: 2.0}\n"
        "  - {t: 3.0, yaw_rate: -0.5}\n"
        "  - {t: 5.0, vx: 0.0, ramp: 1.0}\n"
        "  - {t: 6.5, estop: true}\n",
        "s.yaml");
    EXPECT_DOUBLE_EQ(s.duration_s(), 6.5);
    EXPECT_EQ(s.command_at(0.5).mode, Mode::stand_up);
    EXPECT_EQ(s.command_at(0.5).gait, "stand");
    EXPECT_EQ(s.command_at(1.5).mode, Mode::locomotion);
    EXPECT_DOUBLE_EQ(s.command_at(2.0).vx_mps, 0.0);
    EXPECT_DOUBLE_EQ(s.command_at(3.0).vx_mps, 0.5);
    EXPECT_DOUBLE_EQ(s.command_at(3.0).yaw_rate_radps, -0.5);  // no ramp: a step
    EXPECT_DOUBLE_EQ(s.command_at(4.5).vx_mps, 1.0);
    EXPECT_DOUBLE_EQ(s.command_at(5.5).vx_mps, 0.5);
    EXPECT_DOUBLE_EQ(s.command_at(6.2).vx_mps, 0.0);
    EXPECT_FALSE(s.command_at(6.2).estop);
    EXPECT_TRUE(s.command_at(7.0).estop);
}

TEST(Script, RampStartsFromTheValueInEffect) {
    // A new ramp interrupting a running one starts where the old one had got to.
    const CommandScript s = CommandScript::parse(
        "timeline:\n  - {t: 0, vx: 1.0, ramp: 2.0}\n  - {t: 1.0, vx: 0.0, ramp: 1.0}\n", "s.yaml");
    EXPECT_DOUBLE_EQ(s.command_at(1.0).vx_mps, 0.5);
    EXPECT_DOUBLE_EQ(s.command_at(1.5).vx_mps, 0.25);
    EXPECT_DOUBLE_EQ(s.command_at(2.0).vx_mps, 0.0);
}

TEST(Script, BadFilesNameLineAndKey) {
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0}\n  - {t: 1, vx: .nan}\n").find("s.yaml:3: key 'vx': NaN"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0, yaw_rate: .inf}\n").find("key 'yaw_rate': infinite"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0, vx: fast}\n").find("key 'vx': 'fast' is not a number"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 2}\n  - {t: 1}\n").find("s.yaml:3: key 't': times must not decrease"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {vx: 1}\n").find("key 't'"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0, gait: canter}\n").find("unknown gait 'canter'"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0, mode: fly}\n").find("unknown mode 'fly'"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0, speed: 1}\n").find("key 'speed': unknown key"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0, ramp: -1, vx: 1}\n").find("key 'ramp'"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0, estop: maybe}\n").find("key 'estop'"), std::string::npos);
    EXPECT_NE(error_of_script("timeline: []\n").find("key 'timeline'"), std::string::npos);
    EXPECT_NE(error_of_script("duration: 1\ntimeline:\n  - {t: 3}\n").find("key 'duration'"), std::string::npos);
    EXPECT_NE(error_of_script("timeline:\n  - {t: 0\n").find("YAML syntax error"), std::string::npos);
    EXPECT_EQ(error_of_script("timeline:\n  - {t: 0, vx: 0.3}\n"), "");
}

TEST(CommandMessage, SequenceNumbersIncreaseByOne) {
    CommandMessageBuilder b;
    OperatorCommand cmd;
    cmd.vx_mps = 0.4;
    cmd.gait = "pace";
    cmd.mode = Mode::locomotion;
    for (int64_t i = 0; i < 100; ++i) {
        const operator_command_t m = b.build(cmd, 1000 + i);
        EXPECT_EQ(m.seq, i);
        EXPECT_EQ(m.utime, 1000 + i);
    }
    EXPECT_EQ(b.next_seq(), 100);
    const operator_command_t m = b.build(cmd, 0);
    EXPECT_DOUBLE_EQ(m.v_des_B[0], 0.4);
    EXPECT_EQ(m.gait, "pace");
    EXPECT_EQ(m.mode, +operator_command_t::MODE_LOCOMOTION);
    cmd.estop = true;
    const operator_command_t e = b.build(cmd, 0);
    EXPECT_TRUE(e.estop);
    EXPECT_EQ(e.mode, +operator_command_t::MODE_DAMPING);  // e-stop wins whatever the mode says
    // Round trip through the LCM encoding.
    std::vector<uint8_t> bytes(e.getEncodedSize());
    ASSERT_EQ(e.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    operator_command_t back;
    ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    EXPECT_EQ(back.seq, e.seq);
    EXPECT_EQ(back.gait, "pace");
}

TEST(Keyboard, KeysChangeTheCommandWithinLimits) {
    OperatorConfig c;
    OperatorCommand cmd;
    KeyDecoder dec;
    EXPECT_EQ(apply_key('u', c, &cmd), KeyEffect::changed);
    EXPECT_EQ(cmd.mode, Mode::stand_up);
    EXPECT_EQ(apply_key('4', c, &cmd), KeyEffect::changed);
    EXPECT_EQ(cmd.gait, "trot");
    EXPECT_EQ(cmd.mode, Mode::locomotion);
    for (int i = 0; i < 40; ++i) apply_key('w', c, &cmd);
    EXPECT_DOUBLE_EQ(cmd.vx_mps, c.vx_mps.max);  // steps stop at the limit
    const unsigned char down_arrow[] = {0x1b, '[', 'B'};
    int key = kKeyNone;
    for (unsigned char b : down_arrow) key = dec.feed(b);
    EXPECT_EQ(key, kKeyDown);
    apply_key(key, c, &cmd);
    EXPECT_NEAR(cmd.vx_mps, c.vx_mps.max - c.keyboard.vx_mps, 1e-12);
    apply_key('j', c, &cmd);
    EXPECT_NEAR(cmd.yaw_rate_radps, c.keyboard.yaw_rate_radps, 1e-12);
    apply_key('a', c, &cmd);
    EXPECT_NEAR(cmd.vy_mps, c.keyboard.vy_mps, 1e-12);
    EXPECT_EQ(apply_key('9', c, &cmd), KeyEffect::changed);
    EXPECT_EQ(cmd.gait, "pronk");
    EXPECT_EQ(apply_key('1', c, &cmd), KeyEffect::changed);
    EXPECT_EQ(cmd.gait, "stand");
    apply_key(' ', c, &cmd);
    EXPECT_TRUE(cmd.estop);
    EXPECT_EQ(cmd.mode, Mode::damping);
    EXPECT_DOUBLE_EQ(cmd.vx_mps, 0.0);
    apply_key('3', c, &cmd);  // gait keys do not leave an e-stop
    EXPECT_EQ(cmd.mode, Mode::damping);
    apply_key('u', c, &cmd);
    EXPECT_EQ(cmd.mode, Mode::damping);
    apply_key('r', c, &cmd);
    EXPECT_FALSE(cmd.estop);
    EXPECT_EQ(cmd.mode, Mode::passive);
    EXPECT_EQ(apply_key('z', c, &cmd), KeyEffect::none);
    EXPECT_EQ(apply_key('q', c, &cmd), KeyEffect::quit);
}

TEST(Gamepad, SticksScaleToLimitsButtonsSwitchModes) {
    OperatorConfig c;
    GamepadMapper pad(c);
    OperatorCommand cmd;
    auto axis = [](int n, int16_t v) { return js_event{0, v, JS_EVENT_AXIS, static_cast<uint8_t>(n)}; };
    auto press = [](int n) { return js_event{0, 1, JS_EVENT_BUTTON, static_cast<uint8_t>(n)}; };
    pad.apply(axis(c.gamepad.axis_vx, -32767), &cmd);  // full forward
    EXPECT_NEAR(cmd.vx_mps, c.vx_mps.max, 1e-12);
    pad.apply(axis(c.gamepad.axis_vx, 32767), &cmd);  // full back
    EXPECT_NEAR(cmd.vx_mps, c.vx_mps.min, 1e-12);
    pad.apply(axis(c.gamepad.axis_vx, 2000), &cmd);  // inside the deadband
    EXPECT_DOUBLE_EQ(cmd.vx_mps, 0.0);
    pad.apply(axis(c.gamepad.axis_yaw, -32767), &cmd);  // right stick left: turn left
    EXPECT_NEAR(cmd.yaw_rate_radps, c.yaw_rate_radps.max, 1e-12);
    pad.apply(axis(c.gamepad.axis_vy, 16384), &cmd);  // right: negative vy, half scaled past the deadband
    EXPECT_LT(cmd.vy_mps, 0.0);
    EXPECT_GT(cmd.vy_mps, c.vy_mps.min);
    pad.apply(press(c.gamepad.button_stand_up), &cmd);
    EXPECT_EQ(cmd.mode, Mode::stand_up);
    pad.apply(press(c.gamepad.button_locomotion), &cmd);
    EXPECT_EQ(cmd.mode, Mode::locomotion);
    EXPECT_EQ(cmd.gait, "trot");
    pad.apply(press(c.gamepad.button_gait_next), &cmd);
    EXPECT_EQ(cmd.gait, "running_trot");
    pad.apply(js_event{0, 0, JS_EVENT_BUTTON, static_cast<uint8_t>(c.gamepad.button_gait_next)}, &cmd);  // release
    EXPECT_EQ(cmd.gait, "running_trot");
    pad.apply(press(c.gamepad.button_estop), &cmd);
    EXPECT_TRUE(cmd.estop);
    EXPECT_DOUBLE_EQ(cmd.yaw_rate_radps, 0.0);
    pad.apply(press(c.gamepad.button_stand_up), &cmd);
    EXPECT_EQ(cmd.mode, Mode::damping);
    pad.apply(press(c.gamepad.button_release_estop), &cmd);
    EXPECT_EQ(cmd.mode, Mode::passive);
    EXPECT_EQ(pad.apply(press(c.gamepad.button_quit), &cmd), KeyEffect::quit);
    // Initial-state button events (sent when the device opens) are not presses.
    OperatorCommand fresh;
    pad.apply(js_event{0, 1, JS_EVENT_BUTTON | JS_EVENT_INIT, static_cast<uint8_t>(c.gamepad.button_estop)}, &fresh);
    EXPECT_FALSE(fresh.estop);
}
