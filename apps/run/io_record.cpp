// The controller's per-tick inputs and outputs as exact text (see io_record.h).
#include "apps/run/io_record.h"

#include <stdexcept>

namespace cheetah::run {
namespace {

void put(std::FILE* f, double v) { std::fprintf(f, " %.17g", v); }
void put_n(std::FILE* f, const double* v, int n) {
  for (int i = 0; i < n; ++i) put(f, v[i]);
}

}  // namespace

IoRecorder::IoRecorder(const std::string& path, const IoHeader& h) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("--record-io: cannot write " + path);
  std::fprintf(f_, "cheetah-io 1\nrobot %s\ncontroller %s\nlatency_s %.17g\nrate_hz %.17g\nmodel_scale %.17g\n"
                   "num_legs %d\nend_header\n",
               h.robot_file.c_str(), h.controller_file.c_str(), h.latency_s, h.rate_hz, h.model_scale, h.num_legs);
}

IoRecorder::~IoRecorder() { close(); }

bool IoRecorder::close() {
  if (!f_) return ok_;
  ok_ = !std::ferror(f_);
  ok_ = std::fclose(f_) == 0 && ok_;
  f_ = nullptr;
  return ok_;
}

void IoRecorder::write(const control::SensorInput& in, const control::OperatorInput& op,
                       const control::JointCommands& out) {
  std::fputs("tick", f_);
  put(f_, in.t);
  put_n(f_, in.accel_B.data(), 3);
  put_n(f_, in.gyro_B.data(), 3);
  put(f_, in.quat_WB.w());
  put(f_, in.quat_WB.x());
  put(f_, in.quat_WB.y());
  put(f_, in.quat_WB.z());
  put_n(f_, in.q.data(), 12);
  put_n(f_, in.qd.data(), 12);
  put_n(f_, in.tau.data(), 12);
  for (bool v : in.leg_valid) std::fprintf(f_, " %d", v ? 1 : 0);
  put_n(f_, op.v_des_B.data(), 2);
  put(f_, op.yaw_rate_des);
  put(f_, op.body_height);
  std::fprintf(f_, " %s %d %d", op.gait ? op.gait->name() : "trot", static_cast<int>(op.mode), op.estop ? 1 : 0);
  for (const auto* a : {&out.q_des, &out.qd_des, &out.kp, &out.kd, &out.tau_ff}) put_n(f_, a->data(), 12);
  std::fputc('\n', f_);
}

}  // namespace cheetah::run
