"""ctypes mirrors of the C API's structs (lib/include/cheetahrpc/*.h), field for field and in order.

test/python/test_py_package.py compiles a C program that prints sizeof/offsetof of every struct and compares
them with these, so a change to a header that is not carried over here fails a test instead of corrupting
memory."""
import ctypes as C

NUM_LEGS_MAX = 8                 # CHEETAH_NUM_LEGS_MAX
NUM_JOINTS_MAX = 3 * NUM_LEGS_MAX  # CHEETAH_NUM_JOINTS_MAX
RPC_MAX_SEGMENTS = 32            # CHEETAH_RPC_MAX_SEGMENTS
RPC_MAX_STATUS = 24              # CHEETAH_RPC_MAX_STATUS
SOLVE_STATUS_COUNT = 9  # CHEETAH_SOLVE_STATUS_COUNT
ESTIMATOR_LEGS = 4               # CHEETAH_ESTIMATOR_LEGS
MESSAGE_MAX = 160                # CHEETAH_MESSAGE_MAX

d3 = C.c_double * 3
d9 = C.c_double * 9


# ---- gait.h ----
class GaitDef(C.Structure):
    _fields_ = [("name", C.c_char_p), ("period_s", C.c_double), ("switching_phase", C.c_double),
                ("num_legs", C.c_int), ("offset", C.c_double * NUM_LEGS_MAX)]


class GaitParams(C.Structure):
    _fields_ = [("num_legs", C.c_int), ("max_phase_correction", C.c_double), ("phase_correction_gain", C.c_double),
                ("alpha_max_rad", C.c_double), ("period_min_s", C.c_double), ("period_max_s", C.c_double)]


class GaitLegState(C.Structure):
    _fields_ = [("stance", C.c_int), ("phase", C.c_double), ("subphase", C.c_double),
                ("switching_phase", C.c_double), ("time_remaining_s", C.c_double),
                ("stance_duration_s", C.c_double), ("swing_duration_s", C.c_double)]


# ---- estimation.h ----
class EstimatorParams(C.Structure):
    _fields_ = [("robot_file", C.c_char_p),
                ("use_imu_quaternion", C.c_int), ("kappa_ref", C.c_double), ("bias_gain", C.c_double),
                ("max_gyro_bias", C.c_double), ("accel_compensation_tau_s", C.c_double),
                ("accel_noise", C.c_double), ("position_process_noise", C.c_double),
                ("foot_process_noise", C.c_double), ("foot_position_noise", C.c_double),
                ("foot_velocity_noise", C.c_double), ("foot_height_noise", C.c_double),
                ("swing_noise_scale", C.c_double), ("ground_height", C.c_double),
                ("trust_zero_probability", C.c_double), ("trust_full_probability", C.c_double),
                ("mu_c0", C.c_double), ("sigma_c0", C.c_double), ("mu_c1", C.c_double), ("sigma_c1", C.c_double),
                ("mu_cb0", C.c_double), ("sigma_cb0", C.c_double), ("mu_cb1", C.c_double), ("sigma_cb1", C.c_double),
                ("sigma_phase", C.c_double), ("mu_zg", C.c_double), ("sigma_zg", C.c_double),
                ("sigma_pz", C.c_double), ("mu_fc", C.c_double), ("sigma_fc", C.c_double),
                ("sigma_fz", C.c_double), ("contact_threshold", C.c_double),
                ("use_force_observer", C.c_int), ("force_observer_gain", C.c_double),
                ("early_min_swing_subphase", C.c_double), ("late_grace_s", C.c_double)]


class EstimatorInput(C.Structure):
    _fields_ = [("dt", C.c_double), ("gyro_B", d3), ("accel_B", d3), ("quat_WB_imu", C.c_double * 4),
                ("q", C.c_double * (3 * ESTIMATOR_LEGS)), ("qd", C.c_double * (3 * ESTIMATOR_LEGS)),
                ("tau", C.c_double * (3 * ESTIMATOR_LEGS)), ("scheduled_stance", C.c_int * ESTIMATOR_LEGS),
                ("subphase", C.c_double * ESTIMATOR_LEGS)]


_L = ESTIMATOR_LEGS


class Estimate(C.Structure):
    _fields_ = [("quat_WB", C.c_double * 4), ("R_WB", d9), ("rpy", d3), ("omega_B", d3), ("p_W", d3), ("v_W", d3),
                ("foot_W", d3 * _L), ("f_grf_W", d3 * _L), ("foot_height", C.c_double * _L),
                ("contact_probability", C.c_double * _L), ("contact_prior", C.c_double * _L),
                ("contact_p_height", C.c_double * _L), ("contact_p_force", C.c_double * _L),
                ("contact", C.c_int * _L), ("event", C.c_int * _L), ("action", C.c_int * _L),
                ("use_for_force", C.c_int * _L), ("time_in_event_s", C.c_double * _L)]


# ---- legctl.h ----
class LegctlParams(C.Structure):
    _fields_ = [("robot_file", C.c_char_p), ("omega_swing", C.c_double), ("zeta_swing", C.c_double),
                ("kp_joint_swing", C.c_double), ("kd_joint_swing", C.c_double), ("kd_joint_stance", C.c_double),
                ("kd_safe", C.c_double), ("kp_max", C.c_double), ("kd_max", C.c_double),
                ("lambda_max_kg", C.c_double), ("friction_speed_rad_s", C.c_double), ("feedforward", C.c_int),
                ("gravity_W", d3)]


class LegReference(C.Structure):
    _fields_ = [("mode", C.c_int), ("p_ref_B", d3), ("v_ref_B", d3), ("a_ref_B", d3), ("f_grf_B", d3)]


class JointCommand(C.Structure):
    _fields_ = [("q_des", C.c_double), ("qd_des", C.c_double), ("kp", C.c_double), ("kd", C.c_double),
                ("tau_ff", C.c_double)]


class LegCommand(C.Structure):
    _fields_ = [("joint", JointCommand * 3), ("tau_unclamped", d3), ("saturated", C.c_int), ("fault", C.c_int)]


# ---- rpc.h ----
class RpcOptions(C.Structure):
    _fields_ = [("robot_file", C.c_char_p), ("rpc_file", C.c_char_p), ("heuristics_file", C.c_char_p),
                ("async_", C.c_int), ("delay_compensation", C.c_int), ("print_level", C.c_int),
                ("heuristics", C.c_char_p)]


class RpcInput(C.Structure):
    _fields_ = [("t", C.c_double), ("p_W", d3), ("rpy", d3), ("v_W", d3), ("rpy_rate", d3), ("gait", C.c_int),
                ("num_legs", C.c_int), ("leg_phase", C.c_double * NUM_LEGS_MAX), ("p_foot_W", d3 * NUM_LEGS_MAX),
                ("foot_in_contact", C.c_int * NUM_LEGS_MAX), ("f_applied_W", d3 * NUM_LEGS_MAX),
                ("v_des_B", d3), ("yaw_rate_des", C.c_double), ("height_des", C.c_double), ("ground_z", C.c_double)]


_N = RPC_MAX_SEGMENTS


class RpcPlan(C.Structure):
    _fields_ = [("id", C.c_uint64), ("status", C.c_int), ("ipopt_status", C.c_int), ("iterations", C.c_int),
                ("cost", C.c_double),
                ("solve_time_s", C.c_double), ("t_request", C.c_double), ("t_start", C.c_double),
                ("predicted_delay_s", C.c_double), ("num_segments", C.c_int), ("num_legs", C.c_int),
                ("dt", C.c_double * _N), ("contact", (C.c_uint8 * NUM_LEGS_MAX) * _N),
                ("x", (C.c_double * 12) * (_N + 1)), ("r_W", (d3 * NUM_LEGS_MAX) * _N),
                ("f_W", (d3 * NUM_LEGS_MAX) * _N)]


class RpcStats(C.Structure):
    _fields_ = [("requests_accepted", C.c_uint64), ("requests_busy", C.c_uint64), ("requests_invalid", C.c_uint64),
                ("requests_superseded", C.c_uint64), ("solves", C.c_uint64), ("successes", C.c_uint64),
                ("failures", C.c_uint64), ("internal_errors", C.c_uint64), ("build_errors", C.c_uint64),
                ("timeouts", C.c_uint64), ("published", C.c_uint64), ("last_solve_time_s", C.c_double),
                ("max_solve_time_s", C.c_double), ("filtered_solve_time_s", C.c_double),
                ("status_count", C.c_uint64 * SOLVE_STATUS_COUNT), ("num_ipopt_status", C.c_int),
                ("ipopt_status_code", C.c_int * RPC_MAX_STATUS), ("ipopt_status_count", C.c_uint64 * RPC_MAX_STATUS)]


# ---- controller.h ----
_J = NUM_JOINTS_MAX


class ControllerOptions(C.Structure):
    _fields_ = [("robot_file", C.c_char_p), ("controller_file", C.c_char_p), ("solver_mode", C.c_int),
                ("forced_latency_s", C.c_double), ("solve_rate_hz", C.c_double), ("model_scale", C.c_double),
                ("leg_silent_s", C.c_double), ("imu_timeout_s", C.c_double), ("heuristics", C.c_char_p)]


class Sensors(C.Structure):
    _fields_ = [("t", C.c_double), ("accel_B", d3), ("gyro_B", d3), ("quat_WB", C.c_double * 4),
                ("imu_valid", C.c_int), ("num_legs", C.c_int), ("q", C.c_double * _J), ("qd", C.c_double * _J),
                ("tau", C.c_double * _J), ("leg_valid", C.c_int * NUM_LEGS_MAX)]


class JointCommands(C.Structure):
    _fields_ = [("num_joints", C.c_int), ("q_des", C.c_double * _J), ("qd_des", C.c_double * _J),
                ("kp", C.c_double * _J), ("kd", C.c_double * _J), ("tau_ff", C.c_double * _J)]


class Command(C.Structure):
    _fields_ = [("v_des_B", C.c_double * 2), ("yaw_rate_des", C.c_double), ("body_height", C.c_double),
                ("gait", C.c_int), ("mode", C.c_int), ("estop", C.c_int)]


class ControllerStatus(C.Structure):
    _fields_ = [("mode", C.c_int), ("gait", C.c_int), ("fallback", C.c_int), ("recovering", C.c_int),
                ("tracking", C.c_int), ("new_plan", C.c_int), ("safety_holds", C.c_uint32),
                ("v_cmd_B", C.c_double * 2), ("yaw_rate_cmd", C.c_double), ("num_legs", C.c_int),
                ("scheduled_stance", C.c_int * NUM_LEGS_MAX), ("f_W", d3 * NUM_LEGS_MAX),
                ("footstep_W", d3 * NUM_LEGS_MAX), ("ticks", C.c_uint64), ("fallback_ticks", C.c_uint64),
                ("nonfinite_inputs", C.c_uint64), ("nonfinite_outputs", C.c_uint64),
                ("stale_leg_events", C.c_uint64), ("plans", C.c_uint64), ("solve_failures", C.c_uint64),
                ("last_solve_time_s", C.c_double), ("message", C.c_char * MESSAGE_MAX)]


class ControllerAdaptation(C.Structure):
    _fields_ = [("pitch", C.c_int), ("stepping", C.c_int), ("pitch_a1", C.c_double), ("pitch_a0", C.c_double),
                ("step_a1", C.c_double * 2), ("step_a0", C.c_double * 2), ("cycles", C.c_uint64)]


# C struct name -> ctypes class, and the C field name where it differs (for the layout test).
C_STRUCTS = {
    "cheetah_gait_def": GaitDef, "cheetah_gait_params": GaitParams, "cheetah_gait_leg_state": GaitLegState,
    "cheetah_estimator_params": EstimatorParams, "cheetah_estimator_input": EstimatorInput,
    "cheetah_estimate": Estimate, "cheetah_legctl_params": LegctlParams, "cheetah_leg_reference": LegReference,
    "cheetah_joint_command": JointCommand, "cheetah_leg_command": LegCommand, "cheetah_rpc_options": RpcOptions,
    "cheetah_rpc_input": RpcInput, "cheetah_rpc_plan": RpcPlan, "cheetah_rpc_stats": RpcStats,
    "cheetah_controller_options": ControllerOptions, "cheetah_sensors": Sensors,
    "cheetah_joint_commands": JointCommands, "cheetah_command": Command,
    "cheetah_controller_status": ControllerStatus, "cheetah_controller_adaptation": ControllerAdaptation,
}
C_FIELD_NAMES = {("cheetah_rpc_options", "async_"): "async"}
