/* cheetah-rpc C API: Regularized Predictive Control (thesis chapters 3 and 5).  C99.
 *
 * A cheetah_rpc handle owns the robot model, the RPC parameters (config/rpc/rpc.yaml), the heuristic
 * parameters (config/heuristics/ROBOT.yaml), the IPOPT solver and, in async mode, a solver thread.
 *
 *  - cheetah_rpc_solve: synchronous, in the caller's thread (tools, tests, in-process simulation).
 *  - cheetah_rpc_request / cheetah_rpc_poll: asynchronous, for the control loop.  Both return at once and
 *    do not allocate: request hands the newest input to the solver thread (CHEETAH_ERR_BUSY: the slot was
 *    being read this instant, try next tick); poll copies the newest published plan (CHEETAH_ERR_NOT_READY
 *    before the first).  The input is predicted forward by the filtered solve time before solving (thesis
 *    5.2), so a plan's knot 0 is at time t_start = t_request + predicted_delay_s.  A solve longer than the
 *    maximum solve time (rpc.yaml solver.max_solve_time) is dropped and counted; keep executing the
 *    heuristics then (thesis 5.3).
 *
 * KKT solver: with solver.linear_solver ldl (the default) the library's sparse LDL^T is put into IPOPT 3.11's
 * process-wide MA27 slot (the HSL loader), as a dispatcher that serves only this library's own solves; any
 * other IpoptApplication in the program keeps its solver (MUMPS by default; linear_solver ma27: the HSL
 * library, or a failure without one, as without this library).  solver.linear_solver mumps installs nothing.
 * docs/rpc.md, "Only our applications get it".
 *
 * One thread uses a handle (the solver thread is internal).  Units SI; world frame W z up; legs FR, FL, BR,
 * BL.  Every double input must be finite (CHEETAH_ERR_NOT_FINITE otherwise). */
#ifndef CHEETAHRPC_RPC_H
#define CHEETAHRPC_RPC_H

#include "cheetahrpc/common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CHEETAH_RPC_MAX_SEGMENTS 32
#define CHEETAH_RPC_MAX_STATUS 24

typedef struct cheetah_rpc cheetah_rpc;

/* The outcome of one solve, the library's own (independent of the NLP solver).  Success and acceptable are
 * usable plans; anything else is not published (async) or makes cheetah_rpc_solve return CHEETAH_ERR_SOLVER.
 * IPOPT's own ApplicationReturnStatus is kept beside it as the detail `ipopt_status` (docs/api.md lists the
 * mapping).  The values are fixed; 0 is success as IPOPT's Solve_Succeeded is. */
typedef enum cheetah_solve_status {
  CHEETAH_SOLVE_SUCCESS = 0,        /* converged to solver.tol */
  CHEETAH_SOLVE_ACCEPTABLE = 1,     /* converged to the acceptable tolerance only */
  CHEETAH_SOLVE_MAX_ITERATIONS = 2, /* solver.max_iterations reached */
  CHEETAH_SOLVE_TIME_LIMIT = 3,     /* solver.max_cpu_time (wall clock) ran out */
  CHEETAH_SOLVE_INFEASIBLE = 4,     /* locally infeasible, or feasibility could not be restored */
  CHEETAH_SOLVE_NUMERICAL = 5,      /* numerical trouble (step too small, diverging, step computation, NaN) */
  CHEETAH_SOLVE_INVALID_INPUT = 6,  /* the problem given to the solver is malformed */
  CHEETAH_SOLVE_INTERNAL_ERROR = 7, /* a refused solver option, memory, an exception inside the solver */
  CHEETAH_SOLVE_NOT_SOLVED = 8,     /* no solve has run */
  CHEETAH_SOLVE_STATUS_COUNT = 9
} cheetah_solve_status;
/* ipopt_status when no IPOPT run produced the outcome. */
#define CHEETAH_NO_IPOPT_STATUS (-1000)

/* "success", "acceptable", "max_iterations", "time_limit", "infeasible", "numerical", "invalid_input",
 * "internal_error", "not_solved"; "unknown" for any other value.  Static, never NULL. */
CHEETAH_API const char* cheetah_solve_status_name(int status);
/* 1 for CHEETAH_SOLVE_SUCCESS and CHEETAH_SOLVE_ACCEPTABLE (a usable plan), else 0. */
CHEETAH_API int cheetah_solve_status_usable(int status);

typedef struct cheetah_rpc_options {
  const char* robot_file;       /* default config/robots/mini_cheetah.yaml, search path */
  const char* rpc_file;         /* default config/rpc/rpc.yaml, search path */
  const char* heuristics_file;  /* default config/heuristics/mini_cheetah.yaml, search path */
  int async;                    /* 1 (default): start the solver thread for request/poll */
  int delay_compensation;       /* 1 (default): predict state and phases by the filtered solve time */
  int print_level;              /* IPOPT print level, default 0 */
  const char* heuristics;       /* the locomotion heuristics on (thesis Table 4.1, App. C): "none", "all" or
                                   "NAME[,NAME...]" of translational_stepping, in_place_turning,
                                   high_speed_turning, capture_point, orientation_compensation,
                                   periodic_orientation, height_compensation; NULL (default): the heuristics
                                   file's `enabled` list (all when it has none).  "none" = the base case 4.20.
                                   A bad list: CHEETAH_ERR_INVALID_ARGUMENT naming the valid names */
} cheetah_rpc_options;

/* One solver input: estimated state, gait phases, feet and the operator command. */
typedef struct cheetah_rpc_input {
  double t;                                      /* controller time [s] */
  double p_W[3], rpy[3], v_W[3], rpy_rate[3];   /* CoM position, roll/pitch/yaw, velocity, angle rates */
  int gait;                                      /* index from cheetah_rpc_gait_index (Table 6.1 order) */
  int num_legs;
  double leg_phase[CHEETAH_NUM_LEGS_MAX];        /* scheduled phase of each leg, [0, 1) */
  double p_foot_W[CHEETAH_NUM_LEGS_MAX][3];      /* foot positions [m] */
  int foot_in_contact[CHEETAH_NUM_LEGS_MAX];     /* 1 = foot on the ground now */
  double f_applied_W[CHEETAH_NUM_LEGS_MAX][3];   /* forces applied now, for the delay prediction [N] */
  double v_des_B[3];                             /* commanded velocity, heading frame [m/s] */
  double yaw_rate_des;                           /* [rad/s] */
  double height_des;                             /* CoM height above the ground [m] */
  double ground_z;                               /* [m] */
} cheetah_rpc_input;

/* A solved plan.  Segment k runs from knot k to k+1 over dt[k]; x[k] = (p, rpy, v, rpy rates). */
typedef struct cheetah_rpc_plan {
  uint64_t id;            /* increases per published plan (0 for a synchronous solve) */
  int status;             /* a cheetah_solve_status */
  int ipopt_status;       /* the detail: IPOPT's ApplicationReturnStatus (CHEETAH_NO_IPOPT_STATUS: none) */
  int iterations;
  double cost;
  double solve_time_s;
  double t_request, t_start, predicted_delay_s;
  int num_segments, num_legs;
  double dt[CHEETAH_RPC_MAX_SEGMENTS];
  uint8_t contact[CHEETAH_RPC_MAX_SEGMENTS][CHEETAH_NUM_LEGS_MAX];
  double x[CHEETAH_RPC_MAX_SEGMENTS + 1][12];
  double r_W[CHEETAH_RPC_MAX_SEGMENTS][CHEETAH_NUM_LEGS_MAX][3];  /* footstep vector from the CoM [m] */
  double f_W[CHEETAH_RPC_MAX_SEGMENTS][CHEETAH_NUM_LEGS_MAX][3];  /* ground reaction force [N] */
} cheetah_rpc_plan;

typedef struct cheetah_rpc_stats {
  uint64_t requests_accepted, requests_busy, requests_invalid, requests_superseded;
  uint64_t solves, successes, failures, internal_errors, build_errors, timeouts, published;
  double last_solve_time_s, max_solve_time_s, filtered_solve_time_s;
  /* Solves by outcome: status_count[s] for each cheetah_solve_status s (successes = [0] + [1]). */
  uint64_t status_count[CHEETAH_SOLVE_STATUS_COUNT];
  /* The detail, by IPOPT's code: num_ipopt_status entries used; code -1000 = any other code. */
  int num_ipopt_status;
  int ipopt_status_code[CHEETAH_RPC_MAX_STATUS];        /* IPOPT ApplicationReturnStatus codes ... */
  uint64_t ipopt_status_count[CHEETAH_RPC_MAX_STATUS];  /* ... and how many solves ended with each */
} cheetah_rpc_stats;

CHEETAH_API cheetah_status cheetah_rpc_options_default(cheetah_rpc_options* out);
/* Zero state at the default height, stand gait, all feet in contact under nothing (fill p_foot_W). */
CHEETAH_API cheetah_status cheetah_rpc_input_default(cheetah_rpc_input* out);

/* Loads the three files and creates the solver (and thread).  options NULL = defaults.  Errors:
 * CHEETAH_ERR_FILE (cannot open), CHEETAH_ERR_PARSE (a missing or malformed key, named in the message),
 * CHEETAH_ERR_INTERNAL (no solver in this build).  _ex writes the message to err[errlen]. */
CHEETAH_API cheetah_status cheetah_rpc_create(const cheetah_rpc_options* options, cheetah_rpc** out);
CHEETAH_API cheetah_status cheetah_rpc_create_ex(const cheetah_rpc_options* options, cheetah_rpc** out, char* err,
                                                 size_t errlen);
/* Stops the solver thread (after the solve in progress) and frees the handle; NULL is a no-op. */
CHEETAH_API void cheetah_rpc_destroy(cheetah_rpc* rpc);
CHEETAH_API const char* cheetah_rpc_last_error(const cheetah_rpc* rpc);

/* Index of a Table 6.1 gait by name ("stand", "trot", ...). */
CHEETAH_API cheetah_status cheetah_rpc_gait_index(const char* name, int* out_index);

/* Synchronous solve.  CHEETAH_ERR_SOLVER when the plan is not usable (status neither success nor acceptable;
 * the plan is still written, with its status, ipopt_status and a message naming both). */
CHEETAH_API cheetah_status cheetah_rpc_solve(cheetah_rpc* rpc, const cheetah_rpc_input* input, cheetah_rpc_plan* out);
/* Asynchronous request (CHEETAH_ERR_NOT_READY when the handle was created with async = 0). */
CHEETAH_API cheetah_status cheetah_rpc_request(cheetah_rpc* rpc, const cheetah_rpc_input* input);
/* Newest published plan; *out_is_new (may be NULL) = 1 when it arrived since the previous poll. */
CHEETAH_API cheetah_status cheetah_rpc_poll(cheetah_rpc* rpc, cheetah_rpc_plan* out, int* out_is_new);
CHEETAH_API cheetah_status cheetah_rpc_statistics(cheetah_rpc* rpc, cheetah_rpc_stats* out);

/* Solves an RPC instance file (`rpc-bench --write-instances DIR`, format in docs/rpc.md, "Instance files") exactly as
 * rpc-bench does, without a handle: a solver of its own with the default NLP options (max 100 iterations,
 * tol 1e-6, the ldl KKT solver) and no time limit, a cold start from the instance's references.  The plan has
 * knot 0 at t = 0 (id 0).  Errors: CHEETAH_ERR_FILE, CHEETAH_ERR_PARSE (the offending key in the message),
 * CHEETAH_ERR_INVALID_ARGUMENT (more segments or legs than a plan holds), CHEETAH_ERR_SOLVER (IPOPT did not
 * succeed; the plan is still written).  The message goes to err[errlen] ("" on success). */
CHEETAH_API cheetah_status cheetah_rpc_solve_instance_file(const char* path, cheetah_rpc_plan* out, char* err,
                                                           size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* CHEETAHRPC_RPC_H */
