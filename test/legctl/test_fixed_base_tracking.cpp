// A fixed-base leg in the ODE simulator tracks Bezier swing trajectories under the swing controller
// (2.20-2.23), its joint commands applied through the motor-board law every physics step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "legctl/leg_controller.h"
#include "legctl/swing_trajectory.h"
#include "sim_ode/simulator.h"

using namespace cheetah;

TEST(LegControlInSimulator, FixedBaseLegTracksSwingTrajectories) {
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  sim::Scenario scenario;
  sim::SimOptions opt;
  opt.fixed_base = true;
  opt.fixed_base_height_m = 0.6;
  sim::Simulator s(model, scenario, 1, opt);
  LegController lc(model);
  const double dt = s.dt_s();

  // Swing the front-right and back-left feet back and forth through the air; the other legs hold in swing
  // mode at their start point.
  const int legs[2] = {0, 3};
  Eigen::Vector3d start[4];
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d q(s.sensors().q[3 * i], s.sensors().q[3 * i + 1], s.sensors().q[3 * i + 2]);
    start[i] = foot_position_body(model.legs[i], q);
  }
  SwingTrajectory traj[4];
  const double T_swing = 0.25, stride = 0.12, apex = 0.08;
  double sum_err2 = 0, max_err = 0;
  int n = 0;
  const int cycles = 8;
  double tau[12];
  for (int c = 0; c < cycles; ++c) {
    for (int i = 0; i < 4; ++i) {
      // Each swing starts where the last one ended (lift-off = previous touchdown), alternating forward and
      // back, with a lateral component and a height change between steps.
      const bool moving = (i == legs[0] || i == legs[1]);
      const Eigen::Vector3d from = c == 0 ? start[i] : traj[i].target();
      const Eigen::Vector3d to =
          start[i] + Eigen::Vector3d((c % 2 ? -0.5 : 0.5) * stride, 0.01 * (c % 3), 0.01 * (c % 2));
      traj[i].set(from, moving ? to : start[i], moving ? apex : 0.0, T_swing);
    }
    const int steps = static_cast<int>(std::lround(T_swing / dt));
    for (int k = 0; k < steps; ++k) {
      const sim::Sensors& sen = s.sensors();
      const double phase = (k + 1) * dt / T_swing;  // the command acts over the next step
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d q(sen.q[3 * i], sen.q[3 * i + 1], sen.q[3 * i + 2]);
        const Eigen::Vector3d qd(sen.qd[3 * i], sen.qd[3 * i + 1], sen.qd[3 * i + 2]);
        const SwingSample ref = traj[i].at(phase);
        LegReference r;
        r.mode = LegMode::kSwing;
        r.p_ref_B = ref.p;
        r.v_ref_B = ref.v;
        r.a_ref_B = ref.a;
        LegCommand cmd;
        ASSERT_TRUE(lc.update_leg(i, r, q, qd, Eigen::Matrix3d::Identity(), &cmd)) << lc.last_error();
        for (int j = 0; j < 3; ++j) {  // the motor-board law
          const JointCommand& jc = cmd.joint[j];
          tau[3 * i + j] = jc.kp * (jc.q_des - q[j]) + jc.kd * (jc.qd_des - qd[j]) + jc.tau_ff;
        }
      }
      ASSERT_EQ(s.step(tau), sim::StepStatus::kOk) << s.last_error();
      // Error of the simulated foot (ODE bodies, not our kinematics) against the reference at this time.
      const sim::Truth& t = s.truth();
      const Eigen::Quaterniond qWB(t.quat_WB[0], t.quat_WB[1], t.quat_WB[2], t.quat_WB[3]);
      for (int leg : legs) {
        const Eigen::Vector3d foot_B = qWB.conjugate() * (t.p_foot_W[leg] - t.p_W);
        const double e = (foot_B - traj[leg].at(phase).p).norm();
        if (c > 0) {  // the first swing starts from rest at the nominal pose
          sum_err2 += e * e;
          max_err = std::max(max_err, e);
          ++n;
        }
      }
    }
  }
  const double rms = std::sqrt(sum_err2 / n);
  std::printf("[ measured ] fixed-base swing tracking in ODE: RMS foot error %.2f mm, max %.2f mm "
              "(stride %.0f mm, apex %.0f mm, %.2f s swings)\n",
              1e3 * rms, 1e3 * max_err, 1e3 * stride, 1e3 * apex, T_swing);
  EXPECT_LT(rms, 0.01);
}
