# Operator command ranges and input settings (cheetah-operator --limits).  Every command is clamped to
# these ranges before it is published; NaN or infinite values are refused.
vx:          {min: -1.0, max: 1.5}    # forward velocity, body frame [m/s]
vy:          {min: -0.5, max: 0.5}    # sideways velocity, left positive [m/s]
yaw_rate:    {min: -1.5, max: 1.5}    # [rad/s], counter-clockwise positive
body_height: {min: 0.0,  max: 0.4}    # CoM height [m]; 0 = the robot's nominal height
publish_rate_hz: 50

keyboard:                             # change per key press
  vx_step: 0.1                        # [m/s]
  vy_step: 0.05                       # [m/s]
  yaw_rate_step: 0.1                  # [rad/s]

gamepad:                              # Linux joystick numbering (jstest /dev/input/js0 shows it)
  axis_vx: 1                          # left stick up/down
  axis_vy: 0                          # left stick left/right
  axis_yaw: 3                         # right stick left/right
  deadband: 0.1                       # fraction of stick travel read as zero
  button_stand_up: 0                  # A
  button_estop: 1                     # B (latched)
  button_stand: 2                     # X
  button_locomotion: 3                # Y: locomotion in the selected gait
  button_gait_prev: 4                 # LB
  button_gait_next: 5                 # RB
  button_quit: 6                      # BACK
  button_release_estop: 7             # START
