/* Motor state machine (see motor_fsm.h).  Transitions:
 *   rest  --FC--> motor mode      motor mode --FD--> rest
 *   any   --over-temp--> fault    fault --FD (winding cooled)--> rest;  FC in fault is refused. */
#include "legboard/motor_fsm.h"

#include <stddef.h>

void motor_fsm_init(motor_fsm* fsm, const motor_fsm_hooks* hooks, void* ctx) {
  fsm->mode = MOTOR_REST;
  fsm->hooks = hooks;
  fsm->ctx = ctx;
  if (hooks && hooks->on_enter[MOTOR_REST]) hooks->on_enter[MOTOR_REST](ctx);
}

static motor_mode next_mode(motor_mode m, motor_event ev, int fault_clearable) {
  switch (ev) {
    case MOTOR_EV_ENTER_MOTOR: return m == MOTOR_REST ? MOTOR_MOTOR_MODE : m;
    case MOTOR_EV_EXIT_MOTOR:
      if (m == MOTOR_MOTOR_MODE) return MOTOR_REST;
      if (m == MOTOR_FAULT && fault_clearable) return MOTOR_REST;
      return m;
    case MOTOR_EV_OVER_TEMP: return MOTOR_FAULT;
    default: return m;
  }
}

int motor_fsm_handle(motor_fsm* fsm, motor_event ev, int fault_clearable) {
  const motor_mode to = next_mode(fsm->mode, ev, fault_clearable);
  if (to == fsm->mode) return 0;
  if (fsm->hooks && fsm->hooks->on_exit[fsm->mode]) fsm->hooks->on_exit[fsm->mode](fsm->ctx);
  fsm->mode = to;
  if (fsm->hooks && fsm->hooks->on_enter[to]) fsm->hooks->on_enter[to](fsm->ctx);
  return 1;
}

const char* motor_mode_name(motor_mode m) {
  switch (m) {
    case MOTOR_REST: return "rest";
    case MOTOR_MOTOR_MODE: return "motor";
    case MOTOR_FAULT: return "fault";
    default: return "?";
  }
}
