// Orientation filter and position/velocity Kalman filter against a known trunk motion on four planted feet
// (synthetic ground truth through the same forward kinematics), with biased, noisy sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "estimation/state_estimator.h"
#include "synthetic_trunk.h"

using namespace cheetah;
using namespace cheetah::test;

namespace {

constexpr double kDt = 0.001;
const Eigen::Vector3d kGyroBias(0.01, -0.01, 0.01);  // [rad/s]
constexpr double kGyroNoise = 0.002;                 // [rad/s] per sample
constexpr double kAccelNoise = 0.1;                  // [m/s^2] per sample
constexpr double kEncoderNoise = 2e-4;               // [rad]
constexpr double kEncoderRateNoise = 0.02;           // [rad/s]

double tilt_error(const Eigen::Matrix3d& R_true, const Eigen::Matrix3d& R_est) {
  // Angle between the true and estimated gravity directions in the body: roll/pitch error, blind to yaw.
  const Eigen::Vector3d a = R_true.transpose().col(2), b = R_est.transpose().col(2);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

struct RunResult {
  double max_tilt_deg = 0, rms_tilt_deg = 0, max_roll_deg = 0, max_pitch_deg = 0;
  double vel_rmse = 0, pos_drift_final = 0, pos_err_max = 0;
};

RunResult run(const RobotModel& model, double duration_s, bool use_imu_quat,
              const StateEstimatorParams* override_params = nullptr) {
  SwayingTrunk trunk;
  const auto feet = planted_feet(model, trunk.height);
  StateEstimatorParams params = override_params ? *override_params : StateEstimatorParams{};
  params.orientation.use_imu_quaternion = use_imu_quat;
  StateEstimator est(model, params);
  std::mt19937 rng(42);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto noise3 = [&](double s) { return Eigen::Vector3d(s * n01(rng), s * n01(rng), s * n01(rng)); };

  const TrunkTruth s0 = trunk.at(0.0);
  // Start from the known initial position and velocity, the tilt from one accelerometer sample.
  OrientationFilter init;
  init.reset_from_accel(s0.R_WB.transpose() * (s0.a_W + Eigen::Vector3d(0, 0, 9.81)) + noise3(kAccelNoise));
  est.reset(s0.p_W, s0.v_W, init.quat_WB());

  RunResult r;
  double sum_tilt2 = 0, sum_v2 = 0;
  const int n = static_cast<int>(duration_s / kDt);
  StateEstimatorInput in;
  in.dt = kDt;
  for (int k = 1; k <= n; ++k) {
    const TrunkTruth s = trunk.at(k * kDt);
    in.omega_B = s.omega_B + kGyroBias + noise3(kGyroNoise);
    in.accel_B = s.R_WB.transpose() * (s.a_W + Eigen::Vector3d(0, 0, 9.81)) + noise3(kAccelNoise);
    in.quat_WB_imu = Eigen::Quaterniond(s.R_WB);
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector3d q, qd;
      EXPECT_TRUE(leg_joints(model.legs[i], s, feet[i], &q, &qd));
      // Standing forces: a quarter of the weight per foot, as joint torques tau = J^T (-f_grf).
      const Eigen::Vector3d f_grf_B = s.R_WB.transpose() * Eigen::Vector3d(0, 0, model.mass * 9.81 / 4);
      const Eigen::Vector3d tau = foot_jacobian(model.legs[i], q).transpose() * (-f_grf_B);
      for (int j = 0; j < 3; ++j) {
        in.q[3 * i + j] = q[j] + kEncoderNoise * n01(rng);
        in.qd[3 * i + j] = qd[j] + kEncoderRateNoise * n01(rng);
        in.tau[3 * i + j] = tau[j] + 0.1 * n01(rng);
      }
      in.scheduled_stance[i] = true;
      in.subphase[i] = 0.5;
    }
    EXPECT_TRUE(est.update(in));
    const StateEstimate& e = est.estimate();
    const double tilt = tilt_error(s.R_WB, e.R_WB);
    const Eigen::Vector3d rpy_true = rpy_from_quat(Eigen::Quaterniond(s.R_WB));
    r.max_roll_deg = std::max(r.max_roll_deg, std::fabs(rpy_true.x() - e.rpy.x()) * 180 / M_PI);
    r.max_pitch_deg = std::max(r.max_pitch_deg, std::fabs(rpy_true.y() - e.rpy.y()) * 180 / M_PI);
    r.max_tilt_deg = std::max(r.max_tilt_deg, tilt * 180 / M_PI);
    sum_tilt2 += tilt * tilt;
    sum_v2 += (e.v_W - s.v_W).squaredNorm();
    r.pos_err_max = std::max(r.pos_err_max, (e.p_W - s.p_W).norm());
    if (k == n) r.pos_drift_final = (e.p_W - s.p_W).norm();
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(e.contact[i].contact) << "leg " << i << " at " << k;
  }
  r.rms_tilt_deg = std::sqrt(sum_tilt2 / n) * 180 / M_PI;
  r.vel_rmse = std::sqrt(sum_v2 / n);
  return r;
}

}  // namespace

TEST(StateEstimator, SwayingOnFourLegsMeetsAccuracy) {
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  const RunResult r = run(model, 10.0, false);
  std::printf("[ measured ] roll/pitch: max tilt %.3f deg (roll %.3f, pitch %.3f), rms %.3f deg; "
              "velocity RMSE %.4f m/s; position error max %.4f m, final %.4f m\n",
              r.max_tilt_deg, r.max_roll_deg, r.max_pitch_deg, r.rms_tilt_deg, r.vel_rmse, r.pos_err_max,
              r.pos_drift_final);
  EXPECT_LT(r.max_roll_deg, 1.0);
  EXPECT_LT(r.max_pitch_deg, 1.0);
  EXPECT_LT(r.vel_rmse, 0.05);
  EXPECT_LT(r.pos_err_max, 0.02);
}

TEST(StateEstimator, ThesisOrientationFilterWithoutCompensation) {
  // kappa_ref = 0.1 and no bias integrator, as (2.11)-(2.13) are written: the 0.01 rad/s bias leaves a tilt
  // error of several degrees; this documents why the defaults differ.
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  StateEstimatorParams p;
  p.orientation.kappa_ref = 0.1;
  p.orientation.bias_gain = 0.0;
  p.accel_compensation_tau_s = 0.0;
  const RunResult r = run(model, 10.0, false, &p);
  std::printf("[ measured ] thesis filter: max tilt %.3f deg, velocity RMSE %.4f m/s, position error max %.4f m\n",
              r.max_tilt_deg, r.vel_rmse, r.pos_err_max);
  EXPECT_GT(r.max_tilt_deg, 2.0);
}

TEST(StateEstimator, ImuQuaternionOption) {
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  const RunResult r = run(model, 2.0, true);
  EXPECT_LT(r.max_tilt_deg, 1e-6);
  EXPECT_LT(r.vel_rmse, 0.05);
}

TEST(OrientationFilter, BiasIsLearnedAndThesisGainAloneLeavesTiltError) {
  // Static robot tilted by 5 deg roll, gyro bias 0.01 rad/s on x: with kappa_ref = 0.1 and no bias integrator
  // the tilt error settles near |b| / kappa = 0.1 rad; with the integrator it vanishes.
  const Eigen::Matrix3d R = rot_rpy(0.0873, 0.0, 0.0);
  const Eigen::Vector3d a_B = R.transpose() * Eigen::Vector3d(0, 0, 9.81);
  const Eigen::Vector3d bias(0.01, 0.0, 0.0);
  OrientationFilterParams thesis;
  thesis.kappa_ref = 0.1;
  thesis.bias_gain = 0.0;
  OrientationFilter a(thesis), b;
  a.reset(Eigen::Quaterniond(R));
  b.reset(Eigen::Quaterniond(R));
  for (int k = 0; k < 60000; ++k) {
    ASSERT_TRUE(a.update(kDt, bias, a_B));
    ASSERT_TRUE(b.update(kDt, bias, a_B));
  }
  EXPECT_NEAR(tilt_error(R, a.R_WB()), 0.1, 0.01);
  EXPECT_LT(tilt_error(R, b.R_WB()), 1e-3);
  EXPECT_NEAR(b.gyro_bias().x(), 0.01, 1e-4);
}

TEST(OrientationFilter, KappaDropsUnderHighAcceleration) {
  OrientationFilterParams p;
  OrientationFilter f(p);
  ASSERT_TRUE(f.update(kDt, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)));
  EXPECT_NEAR(f.kappa(), p.kappa_ref, 1e-12);
  ASSERT_TRUE(f.update(kDt, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81 * 1.5)));
  EXPECT_NEAR(f.kappa(), 0.5 * p.kappa_ref, 1e-12);  // (2.13)
  ASSERT_TRUE(f.update(kDt, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81 * 2.5)));
  EXPECT_EQ(f.kappa(), 0.0);
}

TEST(OrientationFilter, RefusesNonFiniteInput) {
  OrientationFilter f;
  const Eigen::Quaterniond before = f.quat_WB();
  EXPECT_FALSE(f.update(kDt, Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d(0, 0, 9.81)));
  EXPECT_FALSE(f.update(-1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)));
  EXPECT_TRUE(f.quat_WB().isApprox(before));
}

TEST(StateEstimator, RefusesNonFiniteJointsAndKeepsEstimate) {
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  StateEstimator est(model);
  StateEstimatorInput in;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) in.q[3 * i + j] = model.legs[i].q_stand[j];
  ASSERT_TRUE(est.update(in));
  const Eigen::Vector3d p = est.estimate().p_W;
  in.qd[4] = NAN;
  EXPECT_FALSE(est.update(in));
  EXPECT_TRUE(est.estimate().p_W.isApprox(p));
  EXPECT_TRUE(est.estimate().p_W.allFinite());
}

namespace {

// The Kalman filter's step written as the thesis' batch update, for the comparison below: dense A and H,
// S = H P H^T + R, a Cholesky factorization of S, z from the same kinematics (2.17-2.19).
struct BatchKF {
  using Vec = PositionVelocityKF::StateVec;
  using Mat = PositionVelocityKF::StateMat;
  static constexpr int kM = PositionVelocityKF::kMeas, kN = PositionVelocityKF::kStates;
  Vec x;
  Mat P;
  void step(const RobotModel& m, const PositionVelocityKFParams& p, double dt, const Eigen::Matrix3d& R,
            const Eigen::Vector3d& w, const Eigen::Vector3d& a, const double* q, const double* qd,
            const double* trust) {
    Eigen::Matrix<double, kM, kN> H = Eigen::Matrix<double, kM, kN>::Zero();
    Eigen::Matrix<double, kM, 1> z, r;
    Mat A = Mat::Identity(), Q = Mat::Zero();
    A.block<3, 3>(0, 3) = dt * Eigen::Matrix3d::Identity();
    const double qa = p.accel_noise * dt;
    Q.diagonal().segment<3>(0).setConstant(p.position_process_noise * p.position_process_noise * dt +
                                           0.25 * qa * qa * dt * dt);
    Q.diagonal().segment<3>(3).setConstant(qa * qa);
    for (int i = 0; i < 4; ++i) {
      const LegParams& leg = m.legs[i];
      const Eigen::Vector3d qi(q[3 * i], q[3 * i + 1], q[3 * i + 2]), qdi(qd[3 * i], qd[3 * i + 1], qd[3 * i + 2]);
      const Eigen::Vector3d pB = foot_position_body(leg, qi);
      const Eigen::Vector3d y_abad(0.0, std::cos(qi[0]), std::sin(qi[0]));
      const Eigen::Vector3d w_shank = R * (w + qdi[0] * Eigen::Vector3d::UnitX() + (qdi[1] + qdi[2]) * y_abad);
      const double k = 1.0 + (1.0 - std::clamp(trust[i], 0.0, 1.0)) * p.swing_noise_scale;
      z.segment<3>(3 * i) = R * pB;
      z.segment<3>(12 + 3 * i) = R * (w.cross(pB) + foot_jacobian(leg, qi) * qdi) -
                                 w_shank.cross(Eigen::Vector3d(0, 0, leg.foot_radius));
      z(24 + i) = p.ground_height + leg.foot_radius;
      r.segment<3>(3 * i).setConstant(p.foot_position_noise * p.foot_position_noise * k);
      r.segment<3>(12 + 3 * i).setConstant(p.foot_velocity_noise * p.foot_velocity_noise * k);
      r(24 + i) = p.foot_height_noise * p.foot_height_noise * k;
      H.block<3, 3>(3 * i, 6 + 3 * i).setIdentity();
      H.block<3, 3>(3 * i, 0) = -Eigen::Matrix3d::Identity();
      H.block<3, 3>(12 + 3 * i, 3) = -Eigen::Matrix3d::Identity();
      H(24 + i, 6 + 3 * i + 2) = 1.0;
      Q.diagonal().segment<3>(6 + 3 * i).setConstant(p.foot_process_noise * p.foot_process_noise * dt * k);
    }
    const Eigen::Vector3d u = R * a + Eigen::Vector3d(0, 0, -p.gravity);
    x.segment<3>(0) += dt * x.segment<3>(3) + 0.5 * dt * dt * u;
    x.segment<3>(3) += dt * u;
    P = A * P * A.transpose() + Q;
    const Eigen::Matrix<double, kM, kM> S = H * P * H.transpose() + Eigen::Matrix<double, kM, kM>(r.asDiagonal());
    const Eigen::LLT<Eigen::Matrix<double, kM, kM>> llt(S);
    const Eigen::Matrix<double, kN, kM> K = llt.solve(H * P).transpose();
    x += K * (z - H * x);
    P = P - K * H * P;
    P = 0.5 * (P + P.transpose()).eval();
  }
};

}  // namespace

// The filter takes its measurements one at a time, each axis's four velocity readings as one
// (position_velocity_kf.h); that must be the batch update up to rounding, with legs going through swing
// (trust 0 .. 1) and the body moving.
TEST(PositionVelocityKF, EqualsTheBatchUpdate) {
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  const PositionVelocityKFParams params;
  PositionVelocityKF kf(model, params);
  SwayingTrunk trunk;
  const auto feet = planted_feet(model, trunk.height);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  BatchKF ref;
  double max_dx = 0.0, max_dP = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const TrunkTruth s = trunk.at(k * kDt);
    double q[12], qd[12], trust[4];
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector3d qi, qdi;
      ASSERT_TRUE(leg_joints(model.legs[i], s, feet[i], &qi, &qdi));
      for (int j = 0; j < 3; ++j) {
        q[3 * i + j] = qi[j] + 0.01 * n01(rng);
        qd[3 * i + j] = qdi[j] + 0.5 * n01(rng);
      }
      // Diagonal pairs alternate between stance and swing every 0.2 s with 20 ms ramps of the trust.
      const double phase = std::fmod(k * kDt + (i == 0 || i == 3 ? 0.0 : 0.2), 0.4);
      trust[i] = std::clamp(std::min(phase, 0.2 - phase) / 0.02, 0.0, 1.0);
    }
    const Eigen::Vector3d w = s.omega_B + 0.05 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d a = s.R_WB.transpose() * (s.a_W + Eigen::Vector3d(0, 0, 9.81)) +
                              0.5 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    ref.x = kf.state();
    ref.P = kf.covariance();
    ASSERT_TRUE(kf.update(kDt, s.R_WB, w, a, q, qd, trust));
    if (k == 0) continue;  // the first update also places the feet
    ref.step(model, params, kDt, s.R_WB, w, a, q, qd, trust);
    max_dx = std::max(max_dx, (kf.state() - ref.x).cwiseAbs().maxCoeff() / ref.x.cwiseAbs().maxCoeff());
    max_dP = std::max(max_dP, (kf.covariance() - ref.P).cwiseAbs().maxCoeff() / ref.P.cwiseAbs().maxCoeff());
  }
  std::printf("[ measured ] sequential vs batch Kalman update over 3 s: max relative difference x %.2e, P %.2e\n",
              max_dx, max_dP);
  EXPECT_LT(max_dx, 1e-12);
  EXPECT_LT(max_dP, 1e-12);
}
