# Mini Cheetah actuators: the motor controllers' settings as the CAN host side and the leg-board emulator
# both use them (apps/hw_bridge/actuator_config.h; docs/can.md, "Bring-up on a real robot").  On a real
# robot, copy this file, set it to what each motor's flash holds and how it is mounted, and name the copy
# in the robot file's `actuators:`.  Every key is optional; an absent key takes the value shown here.
firmware: v2                # v1: velocity field +-45 rad/s, 6-byte reply; v2: +-65 rad/s, 7-byte reply
                            # with the voltage-headroom byte (0..40 V)
gain_convention: joint      # joint: kp, kd are joint-side gains and reach the motor divided by the linkage
                            # ratio squared (knee: 1.555^2 = 2.42), so the joint gets the stiffness asked for;
                            # motor: sent unscaled, as MIT's Cheetah-Software does (the knee joint then gets
                            # 2.42 x the stiffness of the same numbers under `joint`)

motors:                     # per joint, every leg alike: the motor controller's flash settings
  # p_max, v_max, kp_max, kd_max: the fields' ranges (+-p_max rad, +-v_max rad/s at the actuator output,
  # 0..kp_max N m/rad, 0..kd_max N m s/rad); v_max absent: the generation's (45 v1, 65 v2).
  # i_max [A], kt [N m/A at the rotor], gear_ratio (the actuator's own gear): the firmware's I_MAX, KT and GR.
  # Their product is the torque field's range and the firmware's torque limit at the actuator output:
  # 37.5 A x 0.08 N m/A x 6 = 18 N m (a motor left at other flash values has another range, and the host
  # must be told: cheetah-can-check names the range a motor appears to have).
  # gear_ratio also sets the linkage after the actuator: the robot file's joint gear over it (knee 9.33/6).
  abad: {p_max: 12.5, kp_max: 500.0, kd_max: 5.0, i_max: 37.5, kt: 0.08, gear_ratio: 6.0}
  hip:  {p_max: 12.5, kp_max: 500.0, kd_max: 5.0, i_max: 37.5, kt: 0.08, gear_ratio: 6.0}
  knee: {p_max: 12.5, kp_max: 500.0, kd_max: 5.0, i_max: 37.5, kt: 0.08, gear_ratio: 6.0}

mounting:                   # per leg, (abad, hip, knee): frame = sign x linkage x joint + zero_offset [rad]
  # Ours are the simulator's joint conventions (robot file), with the motors zeroed at the joints' zero.
  # A real robot: the signs that make each motor turn as our joint does, and the offsets the calibration
  # of docs/can.md gives (zero_offset = -sign x linkage x q_cal after zeroing at the pose q_cal).
  FR: {sign: [1, 1, 1], zero_offset: [0.0, 0.0, 0.0]}
  FL: {sign: [1, 1, 1], zero_offset: [0.0, 0.0, 0.0]}
  BR: {sign: [1, 1, 1], zero_offset: [0.0, 0.0, 0.0]}
  BL: {sign: [1, 1, 1], zero_offset: [0.0, 0.0, 0.0]}

emulator:                   # the leg-board emulator only (a real motor ignores this block)
  torque_limit: joint_limits  # joint_limits: clamp at the robot file's joints.tau_max (17 / 17 / 26 N m);
                              # current_limit: at I_MAX KT GR, as the firmware does (18 N m at the actuator,
                              # 28 N m at the knee joint).  joint_limits because the controller's tuning and
                              # every published result of this project were made with it.
  tau_ff_cutoff_hz: 500.0     # feed-forward low-pass; the firmware's is about 670 Hz.  500 for the same reason.
  watchdog_timeout_s: 0.025   # no command this long zeroes kp, kd, tau_ff, p_des, v_des
