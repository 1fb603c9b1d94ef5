/* Motor state machine of one motor controller: rest, motor mode, fault, with enter/exit hooks. */
#ifndef LEGBOARD_MOTOR_FSM_H
#define LEGBOARD_MOTOR_FSM_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum motor_mode { MOTOR_REST = 0, MOTOR_MOTOR_MODE = 1, MOTOR_FAULT = 2, MOTOR_MODE_COUNT } motor_mode;

typedef enum motor_event {
  MOTOR_EV_ENTER_MOTOR, /* special frame FC */
  MOTOR_EV_EXIT_MOTOR,  /* special frame FD */
  MOTOR_EV_OVER_TEMP,   /* the thermal model passed the fault temperature */
  MOTOR_EV_COUNT
} motor_event;

/* Hooks run on a transition: exit of the old mode, then enter of the new one. */
typedef void (*motor_hook)(void* ctx);
typedef struct motor_fsm_hooks {
  motor_hook on_enter[MOTOR_MODE_COUNT];
  motor_hook on_exit[MOTOR_MODE_COUNT];
} motor_fsm_hooks;

typedef struct motor_fsm {
  motor_mode mode;
  const motor_fsm_hooks* hooks; /* may be NULL */
  void* ctx;
} motor_fsm;

void motor_fsm_init(motor_fsm* fsm, const motor_fsm_hooks* hooks, void* ctx);
/* Applies an event; `fault_clearable` says whether a fault may be left now (winding cooled down).
 * Returns 1 when the mode changed. */
int motor_fsm_handle(motor_fsm* fsm, motor_event ev, int fault_clearable);
const char* motor_mode_name(motor_mode m);

#ifdef __cplusplus
}
#endif

#endif
