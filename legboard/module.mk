# Leg-board firmware (C99): protocol, motor FSM, control law, thermal model, board, CAN transports.
LEGBOARD_SRCS += legboard/mc_protocol.c legboard/motor_fsm.c legboard/motor_control.c \
                 legboard/motor_thermal.c legboard/legboard.c legboard/can_transport.c \
                 legboard/can_socketcan.c legboard/can_udp.c legboard/can_mem.c
LEGBOARD_LIBS := -lm
