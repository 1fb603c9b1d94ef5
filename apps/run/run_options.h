// Options of one in-process experiment (cheetah-run): robot, terrain, command timeline, disturbances,
// controller model error, RPC latency or rate, duration.  Parsed from the command line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "control/heuristic_adaptation.h"
#include "heuristics/heuristic_params.h"

namespace cheetah::run {

// cheetah-run's replanning rate unless --rpc-rate-hz says otherwise: a fixed number of solves per simulated
// second keeps a run's cost independent of how fast each solve is (docs/controller.md, "Solver latency").
constexpr double kDefaultRpcRateHz = 100.0;

struct Push {
  double t_s = 0.0;        // when
  double impulse_Ns = 0.0; // magnitude [N s]
  double az_deg = 0.0;     // horizontal direction in the body frame (0 = forward, 90 = left)
  int leg = -1;            // -1: at the trunk's CoM (--push); 0..3: at that leg's shank centre (--hit)
};

// --weight NAME=A,B,C: one RPC weight block replaced (rpc::kRpcWeightNames).
struct WeightOverride {
  std::string name;
  double v[3] = {0, 0, 0};
};

// One step of the velocity timeline: from t_s on, command (vx, vy, yaw_rate).
struct CommandStep {
  double t_s = 0.0;
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
};

// From t_s (after the start of locomotion) on, the operator asks for this gait.
struct GaitStep {
  double t_s = 0.0;
  std::string gait;
};

struct RunOptions {
  std::string robot = "mini_cheetah";        // config/robots/<robot>.yaml (or a path ending in .yaml)
  std::string gait = "trot";
  std::string terrain = "flat";              // config/scenarios/<terrain>.yaml
  std::string scenario;                      // explicit scenario file (overrides terrain)
  std::string controller_config;             // default config/controller/<robot>.yaml
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0; // constant command after start_s
  std::vector<CommandStep> timeline;         // when set, replaces vx/vy/yaw_rate
  double start_s = 1.5;                      // stand-up and settle before locomotion starts
  double duration_s = 5.0;
  std::vector<Push> pushes;  // --push and --hit, in the order given
  double drop_m = 0.0;                       // initial CoM height above standing [m] (0 = none)
  double model_scale = 1.0;                  // the controller's body length/width relative to the robot
  double rpc_latency_ms = -1.0;              // < 0: measured solve time
  double rpc_rate_hz = kDefaultRpcRateHz;    // > 0: at most this many requests per simulated second
  double solve_model_base_ms = 0.0;          // --rpc-solve-model BASE_MS:PER_ITER_MS (per_iter < 0: off)
  double solve_model_per_iter_ms = -1.0;
  double rpc_max_solve_ms = -1.0;            // >= 0: plans later than this are dropped (< 0: the RPC file's)
  double rpc_spike_ms = 0.0;                 // with rpc_spike_every > 0: every N-th solve takes this long
  int rpc_spike_every = 0;
  bool plan_tracking = true;                 // false: the controller file's tracking off (max_correction 0)
  long seed = 1;
  bool ideal_actuators = false;
  bool json = false;
  std::string trace;                         // write a CSV trace here (for plots)
  std::string plan_trace;                    // write every arriving RPC plan here, one JSON object per line
  std::vector<GaitStep> gait_steps;          // --gait-at T:GAIT (repeatable): gait switches during the run
  double body_height = 0.0;                  // 0: nominal
  std::optional<HeuristicSet> heuristics;    // --heuristics: replaces the heuristics file's `enabled` list
  std::string heuristics_file;               // --heuristics-file: replaces the controller file's heuristics file
  std::optional<bool> period_adaptation;     // --gait-period adapt|fixed: replaces the file's gait.period_adaptation
  std::optional<control::AdaptationConfig> adapt;  // --adapt: replaces the controller file's adaptation list
                                             // (only its pitch / stepping switches are used)
  std::vector<WeightOverride> weights;      // --weight (repeatable): RPC weight blocks replaced, in order
  std::string record_io;                     // write the controller's inputs and outputs per tick here
                                             // (apps/run/io_record.h; replayed by test/capi/replay_io.c)
};

// Parses argv; throws std::runtime_error with a one-line message naming the flag.
RunOptions parse_run_options(int argc, const char* const* argv);
std::string run_usage();

}  // namespace cheetah::run
