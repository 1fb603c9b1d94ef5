// cheetah-run --record-io FILE: per tick, the controller's inputs (the sensors as the controller saw them,
// the operator command in force) and outputs (the joint commands), as text with %.17g numbers (exact: they
// read back to the same doubles), so that another implementation can be fed the same inputs and compared
// tick for tick (test/capi/replay_io.c does so through the C API).
//
// Format, one record a line, whitespace-separated:
//   cheetah-io 1
//   robot PATH            controller PATH        (as cheetah-run loaded them)
//   latency_s X           (forced RPC latency; -1: each solve's CPU time, not reproducible)
//   rate_hz X             model_scale X          num_legs N
//   end_header
//   tick t  accel_B[3] gyro_B[3] quat_WB[4](w x y z)  q[3N] qd[3N] tau[3N] leg_valid[N]
//        v_des_B[2] yaw_rate_des body_height GAIT_NAME mode estop
//        q_des[3N] qd_des[3N] kp[3N] kd[3N] tau_ff[3N]
#pragma once

#include <cstdio>
#include <string>

#include "control/locomotion_controller.h"

namespace cheetah::run {

struct IoHeader {
  std::string robot_file, controller_file;
  double latency_s = -1.0, rate_hz = 0.0, model_scale = 1.0;
  int num_legs = 4;
};

class IoRecorder {
 public:
  // Throws std::runtime_error when the file cannot be written.
  IoRecorder(const std::string& path, const IoHeader& header);
  ~IoRecorder();
  IoRecorder(const IoRecorder&) = delete;
  IoRecorder& operator=(const IoRecorder&) = delete;
  void write(const control::SensorInput& in, const control::OperatorInput& op, const control::JointCommands& out);
  // Flushes and closes; false when any write failed (disk full).
  bool close();
  const std::string& path() const { return path_; }

 private:
  std::FILE* f_ = nullptr;
  bool ok_ = true;
  std::string path_;
};

}  // namespace cheetah::run
