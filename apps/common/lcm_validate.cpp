#include "apps/common/lcm_validate.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace cheetah {
namespace apps {

namespace {
using B = MessageBounds;

bool all_within(const double* v, int n, double bound) {
    for (int i = 0; i < n; ++i) {
        if (std::fabs(v[i]) > bound) return false;
    }
    return true;
}
bool all_probability(const double* v, int n) {
    for (int i = 0; i < n; ++i) {
        if (v[i] < 0.0 || v[i] > 1.0) return false;
    }
    return true;
}
bool unit_quaternion(const double* q) {
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return std::fabs(norm - 1.0) <= B::kQuatNormTol;
}
constexpr const char* kNonFinite = "non-finite value";
}  // namespace

bool all_finite(const double* values, int count) {
    for (int i = 0; i < count; ++i) {
        if (!std::isfinite(values[i])) return false;
    }
    return true;
}

bool is_known_gait(const char* name) {
    static const char* const kGaits[] = {"stand", "amble",  "walking_trot",  "trot", "running_trot",
                                         "pace",  "bound",  "rotary_gallop", "pronk"};
    for (const char* g : kGaits) {
        if (std::strcmp(g, name) == 0) return true;
    }
    return false;
}

const char* raw_problem(const operator_command_t*, const void* data, int size) {
    // Fingerprint, utime, seq, v_des_B[2], yaw_rate_des, body_height: 56 bytes, then gait's big-endian length.
    constexpr int kGaitLengthAt = 8 + 8 + 8 + 16 + 8 + 8;
    if (size < kGaitLengthAt + 4) return nullptr;  // too short: the decoder refuses it itself
    const auto* b = static_cast<const unsigned char*>(data) + kGaitLengthAt;
    const uint32_t len = (uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | uint32_t{b[3]};
    if (len == 0 || len > static_cast<uint32_t>(size)) return "string length out of range";
    return nullptr;
}

const char* message_problem(const operator_command_t& m) {
    if (!all_finite(m.v_des_B, 2) || !std::isfinite(m.yaw_rate_des) || !std::isfinite(m.body_height)) return kNonFinite;
    if (!all_within(m.v_des_B, 2, B::kSpeed_mps)) return "velocity out of range";
    if (std::fabs(m.yaw_rate_des) > B::kRate_radps) return "yaw rate out of range";
    if (m.body_height < 0.0 || m.body_height > 2.0) return "body height out of range";
    if (m.mode < operator_command_t::MODE_PASSIVE || m.mode > operator_command_t::MODE_DAMPING) return "mode out of range";
    if (m.seq < 0) return "negative sequence number";
    if (!is_known_gait(m.gait.c_str())) return "unknown gait";
    return nullptr;
}

const char* message_problem(const imu_t& m) {
    if (!all_finite(m.accel_B, 3) || !all_finite(m.gyro_B, 3) || !all_finite(m.quat_WB, 4)) return kNonFinite;
    if (!all_within(m.accel_B, 3, B::kAccel_mps2)) return "acceleration out of range";
    if (!all_within(m.gyro_B, 3, B::kRate_radps)) return "angular rate out of range";
    if (!unit_quaternion(m.quat_WB)) return "quaternion not unit norm";
    return nullptr;
}

const char* message_problem(const sim_truth_t& m) {
    if (!all_finite(m.p_W, 3) || !all_finite(m.quat_WB, 4) || !all_finite(m.v_W, 3) || !all_finite(m.omega_B, 3) ||
        !all_finite(m.q, 12) || !all_finite(m.qd, 12) || !all_finite(m.p_foot_W, 12) || !all_finite(m.f_foot_W, 12) ||
        !std::isfinite(m.real_time_factor)) {
        return kNonFinite;
    }
    if (!all_within(m.p_W, 3, B::kPosition_m) || !all_within(m.p_foot_W, 12, B::kPosition_m)) return "position out of range";
    if (!unit_quaternion(m.quat_WB)) return "quaternion not unit norm";
    if (!all_within(m.v_W, 3, B::kSpeed_mps) || !all_within(m.omega_B, 3, B::kRate_radps)) return "velocity out of range";
    if (!all_within(m.q, 12, B::kJointPos_rad) || !all_within(m.qd, 12, B::kJointVel_radps)) return "joint state out of range";
    if (!all_within(m.f_foot_W, 12, B::kForce_N)) return "force out of range";
    if (m.step < 0) return "negative step";
    return nullptr;
}

const char* message_problem(const motor_state_t& m) {
    if (!all_finite(m.q, 3) || !all_finite(m.qd, 3)) return kNonFinite;
    if (!all_within(m.q, 3, B::kJointPos_rad) || !all_within(m.qd, 3, B::kJointVel_radps)) return "joint state out of range";
    if (m.step < 0) return "negative step";
    return nullptr;
}

const char* message_problem(const motor_torque_t& m) {
    if (!all_finite(m.tau, 3)) return kNonFinite;
    if (!all_within(m.tau, 3, B::kTorque_Nm)) return "torque out of range";
    if (m.step < 0) return "negative step";
    return nullptr;
}

const char* message_problem(const sim_control_t& m) {
    if (!all_finite(m.impulse_W, 3) || !all_finite(m.point_B, 3)) return kNonFinite;
    if (m.command < sim_control_t::CMD_PAUSE || m.command > sim_control_t::CMD_QUIT) return "command out of range";
    if (!all_within(m.impulse_W, 3, 1.0e3) || !all_within(m.point_B, 3, 10.0)) return "push out of range";
    return nullptr;
}

const char* message_problem(const state_estimate_t& m) {
    if (!all_finite(m.p_W, 3) || !all_finite(m.v_W, 3) || !all_finite(m.quat_WB, 4) || !all_finite(m.rpy, 3) ||
        !all_finite(m.omega_B, 3) || !all_finite(m.p_foot_W, 12)) {
        return kNonFinite;
    }
    if (!unit_quaternion(m.quat_WB)) return "quaternion not unit norm";
    if (!all_within(m.v_W, 3, B::kSpeed_mps) || !all_within(m.omega_B, 3, B::kRate_radps)) return "velocity out of range";
    return nullptr;
}

const char* message_problem(const contact_estimate_t& m) {
    if (!all_finite(m.p_contact, 4) || !all_finite(m.p_phase, 4) || !all_finite(m.p_height, 4) ||
        !all_finite(m.p_force, 4) || !all_finite(m.f_foot_est_W, 12) || !all_finite(m.phase, 4)) {
        return kNonFinite;
    }
    if (!all_probability(m.p_contact, 4) || !all_probability(m.p_phase, 4) || !all_probability(m.p_height, 4) ||
        !all_probability(m.p_force, 4)) {
        return "probability outside [0, 1]";
    }
    if (!all_probability(m.phase, 4)) return "phase outside [0, 1]";
    for (int i = 0; i < 4; ++i) {
        if (m.event[i] < contact_estimate_t::EVENT_NORMAL || m.event[i] > contact_estimate_t::EVENT_LATE_CONTACT) {
            return "event out of range";
        }
    }
    return nullptr;
}

const char* message_problem(const rpc_plan_t& m) {
    if (m.n < 0 || m.n > B::kPlanSegmentsMax) return "segment count out of range";
    const size_t n = static_cast<size_t>(m.n);
    if (m.dt.size() != n || m.x.size() != n || m.contact.size() != n || m.r_W.size() != n || m.f_W.size() != n) {
        return "array sizes disagree with n";
    }
    if (!all_finite(m.dt.data(), m.n) || !std::isfinite(m.solve_time_ms) || !std::isfinite(m.cost)) return kNonFinite;
    for (size_t k = 0; k < n; ++k) {
        if (m.x[k].size() != 12 || m.r_W[k].size() != 12 || m.f_W[k].size() != 12 || m.contact[k].size() != 4) {
            return "array sizes disagree with n";
        }
        if (!all_finite(m.x[k].data(), 12) || !all_finite(m.r_W[k].data(), 12) || !all_finite(m.f_W[k].data(), 12)) {
            return kNonFinite;
        }
        if (m.dt[k] < 0.0 || !all_within(m.f_W[k].data(), 12, B::kForce_N)) return "plan value out of range";
    }
    if (m.solve_time_ms < 0.0) return "negative solve time";
    return nullptr;
}

const char* message_problem(const controller_status_t& m) {
    if (!std::isfinite(m.loop_period_us_mean) || !std::isfinite(m.loop_jitter_us_max) || !std::isfinite(m.rpc_rate_hz) ||
        !std::isfinite(m.solve_ms_median) || !std::isfinite(m.fallback_fraction)) {
        return kNonFinite;
    }
    if (m.mode < operator_command_t::MODE_PASSIVE || m.mode > operator_command_t::MODE_DAMPING) return "mode out of range";
    if (m.fallback_fraction < 0.0 || m.fallback_fraction > 1.0) return "fraction outside [0, 1]";
    if (m.deadline_misses < 0 || m.rpc_failures < 0 || m.can_timeouts < 0 || m.bad_messages < 0 ||
        m.operator_messages < 0 || m.operator_seq_gaps < 0) {
        return "negative counter";
    }
    return nullptr;
}

const char* message_problem(const legboard_status_t& m) {
    if (!all_finite(m.winding_temp_C, 3) || !all_finite(m.torque_limit, 3)) return kNonFinite;
    if (m.leg < 0 || m.leg > 3) return "leg index out of range";
    for (int j = 0; j < 3; ++j) {
        if (m.mode[j] < 0 || m.mode[j] > 2) return "motor mode out of range";
        if (m.fault[j] < legboard_status_t::FAULT_NONE || m.fault[j] > legboard_status_t::FAULT_OVER_TEMP) return "fault out of range";
    }
    if (m.frames_rx < 0 || m.frames_bad < 0 || m.watchdog_trips < 0) return "negative counter";
    return nullptr;
}

}  // namespace apps
}  // namespace cheetah
