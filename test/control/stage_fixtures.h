// Shared by the stage tests (test_contact_stage.cpp, test_plan_executor.cpp, test_leg_references.cpp,
// test_locomotion_controller.cpp): the shipped Mini Cheetah configuration and an RPC scheduler that records
// the requests it is given and hands out a plan the test makes.
#pragma once

#include <memory>
#include <vector>

#include "control/controller_config.h"
#include "control/rpc_scheduler.h"
#include "heuristics/heuristic_params.h"
#include "model/robot_model.h"
#include "rpc/problem_builder.h"
#include "rpc/rpc_config.h"

namespace cheetah::control::testing {

// The shipped files, controller file first (it names the RPC and heuristics files).
struct ShippedConfig {
  RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  ControllerConfig ccfg = load_controller_config("config/controller/mini_cheetah.yaml");
  rpc::RpcConfig rcfg = rpc::load_rpc_config(ccfg.rpc_config);
  HeuristicParams hp = load_heuristic_params(ccfg.heuristics);
  rpc::RpcBuilderContext context() const { return rpc::make_builder_context(model, rcfg, hp); }
};

// What the test sees of the scheduler after it was moved into its owner.
struct SchedulerLog {
  bool wants = true;                        // wants_request() answers this
  const rpc::RpcPlan* plan = nullptr;       // poll() returns this
  bool plan_is_new = false;                 // poll()'s *is_new
  std::vector<rpc::RpcRequest> requests;    // every request() in order
  int polls = 0;
};

class RecordingScheduler final : public RpcScheduler {
 public:
  RecordingScheduler(rpc::RpcBuilderContext ctx, SchedulerLog* log) : ctx_(std::move(ctx)), log_(log) {}
  bool wants_request(double) const override { return log_->wants; }
  void request(const rpc::RpcRequest& r) override { log_->requests.push_back(r); }
  const rpc::RpcPlan* poll(double, bool* is_new) override {
    ++log_->polls;
    *is_new = log_->plan_is_new;
    return log_->plan;
  }
  RpcSchedulerStats stats() const override {
    RpcSchedulerStats s;
    s.requests = log_->requests.size();
    return s;
  }
  const rpc::RpcBuilderContext& context() const override { return ctx_; }

 private:
  rpc::RpcBuilderContext ctx_;
  SchedulerLog* log_;
};

}  // namespace cheetah::control::testing
