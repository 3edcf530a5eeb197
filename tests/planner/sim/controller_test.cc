#include "planner/sim/controller.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

using testing::MujocoTest;

Matrix7 RandomInertia(unsigned seed) {
  std::srand(seed);
  const Matrix7 A = Matrix7::Random();
  return A * A.transpose() + 0.1 * Matrix7::Identity();
}

TEST(ControllerTest, DoubleDiagonalizationWithUniformStiffnessIsScaledMatrixSquareRoot) {
  // For K = k I the design reduces to D = 2 zeta sqrt(k) M^(1/2): an independent reference.
  ImpedanceConfig config;
  config.stiffness_Nm_per_rad = Vector7::Constant(200.0);
  config.damping_ratio = 0.7;
  const ImpedanceController c(config, Vector7::Constant(100.0));
  const Matrix7 M = RandomInertia(3);
  const Matrix7 D = c.DesignDamping(M);
  const Matrix7 expected = 2.0 * 0.7 * std::sqrt(200.0) * Eigen::SelfAdjointEigenSolver<Matrix7>(M).operatorSqrt();
  EXPECT_LE((D - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
}

TEST(ControllerTest, DesignIsModallyDampedForNonUniformStiffness) {
  ImpedanceConfig config;
  config.stiffness_Nm_per_rad << 300, 250, 200, 150, 100, 50, 20;
  config.damping_ratio = 0.45;
  const ImpedanceController c(config, Vector7::Constant(100.0));
  const Matrix7 M = RandomInertia(11);
  const Matrix7 K = config.stiffness_Nm_per_rad.asDiagonal();
  const Matrix7 D = c.DesignDamping(M);
  EXPECT_LE((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-10);
  // In the modal coordinates of (K, M), D is diagonal with 2 zeta sqrt(lambda_i).
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix7> modes(K, M);
  const Matrix7 V = modes.eigenvectors();
  const Matrix7 modal = V.transpose() * D * V;
  for (int i = 0; i < kArmDof; ++i) {
    EXPECT_NEAR(modal(i, i), 2 * 0.45 * std::sqrt(modes.eigenvalues()[i]), 1e-8);
    for (int j = 0; j < kArmDof; ++j) {
      if (i != j) {
        EXPECT_NEAR(modal(i, j), 0.0, 1e-8);
      }
    }
  }
}

TEST(ControllerTest, RejectsBadConfig) {
  ImpedanceConfig c;
  c.stiffness_Nm_per_rad[2] = -1;
  EXPECT_THROW(ImpedanceController(c, Vector7::Ones()), std::invalid_argument);
  c = ImpedanceConfig{};
  c.damping_update_steps = 0;
  EXPECT_THROW(ImpedanceController(c, Vector7::Ones()), std::invalid_argument);
  EXPECT_THROW(ImpedanceController(ImpedanceConfig{}, Vector7::Zero()), std::invalid_argument);
}

class ControllerSimTest : public MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");
};

TEST_F(ControllerSimTest, RobotInertiaMatchesFullMatrix) {
  const mjModel& m = scenario_.model();
  UniqueMjData d = MakeData(m);
  ImpedanceState c;
  InitialState(scenario_).Restore(m, d.get(), &c);
  mj_forward(&m, d.get());
  std::vector<double> full(m.nv * m.nv);
  mj_fullM(&m, full.data(), d->qM);
  const Matrix7 M = RobotInertia(m, *d);
  for (int i = 0; i < kArmDof; ++i) {
    for (int j = 0; j < kArmDof; ++j) EXPECT_DOUBLE_EQ(M(i, j), full[i * m.nv + j]);
  }
}

TEST_F(ControllerSimTest, GravityCompensationHoldsTheStartPose) {
  // Without contact, the arm held at q0 for 5 s drifts less than 1e-3 rad on every joint.
  const Vector7 q0 = scenario_.config().initial_q_rad;
  ParticleSimulator sim(scenario_);
  Particle p{InitialState(scenario_), scenario_.NominalParams()};
  const Reference chunk = MakeHold(q0, 0.1, scenario_.model().opt.timestep);
  double drift = 0.0;
  for (int i = 0; i < 50; ++i) {
    const PropagationResult r = sim.Simulate(p, chunk);
    ASSERT_TRUE(r.stable());
    EXPECT_EQ(r.max_penetration_m, 0.0);  // no contact
    const Eigen::Map<const Vector7> q(r.end_state.mj.data() + 1);
    drift = std::max(drift, (q - q0).cwiseAbs().maxCoeff());
    p.state = r.end_state;
  }
  EXPECT_NEAR(p.state.time_s(), 5.0, 1e-9);
  EXPECT_LT(drift, 1e-3);
  RecordProperty("max_drift_rad", std::to_string(drift));
}

TEST_F(ControllerSimTest, GravityLoadWouldSagTheShoulderWithoutCompensation) {
  // Puts the 1e-3 rad bound above in scale: uncompensated, K alone would let the shoulder sag
  // by g_2(q0) / K = more than 0.05 rad.
  const mjModel& m = scenario_.model();
  UniqueMjData d = MakeData(m);
  ImpedanceState c;
  InitialState(scenario_).Restore(m, d.get(), &c);
  mj_forward(&m, d.get());
  // Static sag predicted without compensation: K^-1 g(q0) on the shoulder exceeds 1e-3 rad by far.
  EXPECT_GT(std::abs(d->qfrc_bias[1]) / 200.0, 0.05);
}

// The control law itself, on the iiwa of PEG away from rest: Apply writes
//   tau = M(q) qdd_d + K (q_d - q) + D (qd_d - qd) + c(q, qd)
// with M from mj_fullM, the bias c from mj_rne (gravity and Coriolis, computed here independently of
// mj_step1's qfrc_bias) and D the design for that M; every term is non-zero in every joint.
TEST_F(ControllerSimTest, AppliedTorqueIsTheImpedanceLawOnMujocoTerms) {
  const mjModel& m = scenario_.model();
  UniqueMjData d = MakeData(m);
  ImpedanceState state;
  InitialState(scenario_).Restore(m, d.get(), &state);
  Vector7 dq, v;
  dq << 0.05, -0.04, 0.03, -0.02, 0.06, -0.05, 0.04;
  v << 0.3, -0.2, 0.25, -0.15, 0.1, -0.3, 0.2;
  for (int i = 0; i < kArmDof; ++i) {
    d->qpos[i] += dq[i];
    d->qvel[i] = v[i];
  }
  ReferencePoint ref;
  ref.q = scenario_.config().initial_q_rad;
  ref.qd << -0.1, 0.2, -0.05, 0.15, -0.25, 0.05, -0.1;
  ref.qdd << 1.0, -0.5, 0.75, -1.25, 0.5, -0.25, 2.0;
  const ImpedanceController& c = scenario_.controller();
  state.steps_until_design = 0;  // D designed from this M
  mj_step1(&m, d.get());
  const double ratio = c.Apply(m, d.get(), ref, &state);

  std::vector<mjtNum> full(m.nv * m.nv), rne(m.nv);
  mj_fullM(&m, full.data(), d->qM);
  mj_rne(&m, d.get(), 0, rne.data());
  Matrix7 M;
  for (int i = 0; i < kArmDof; ++i) {
    for (int j = 0; j < kArmDof; ++j) M(i, j) = full[i * m.nv + j];
  }
  const Eigen::Map<const Vector7> q(d->qpos), qd(d->qvel), bias(rne.data());
  const Vector7 K = c.config().stiffness_Nm_per_rad;
  const Vector7 expected = M * ref.qdd + K.cwiseProduct(ref.q - q) + c.DesignDamping(M) * (ref.qd - qd) + bias;
  double expected_ratio = 0.0;
  for (int i = 0; i < kArmDof; ++i) {
    ASSERT_LT(std::abs(expected[i]), c.torque_limits_Nm()[i]) << "joint " << i + 1 << " would clip";
    EXPECT_NEAR(d->qfrc_applied[i], expected[i], 1e-9 * (1 + std::abs(expected[i]))) << "joint " << i + 1;
    expected_ratio = std::max(expected_ratio, std::abs(expected[i]) / c.torque_limits_Nm()[i]);
    // Each term matters in this state (the test would see any one dropped).
    EXPECT_GT(std::abs((M * ref.qdd)[i]), 1e-3) << "joint " << i + 1;
  }
  EXPECT_GT(std::abs(bias[1]), 1.0) << "the shoulder carries the arm's weight";
  EXPECT_NEAR(ratio, expected_ratio, 1e-12);
  // The damping design is kept for damping_update_steps steps, then redesigned.
  EXPECT_EQ(state.steps_until_design, c.config().damping_update_steps - 1);
}

// The torque bound clamps each joint at its own limit, keeping the sign, and leaves the joints
// within their limits as they are; the returned ratio is the largest |tau_i| / limit_i before
// clipping.
TEST_F(ControllerSimTest, TorqueBoundClampsEachJointAtItsOwnLimit) {
  const mjModel& m = scenario_.model();
  UniqueMjData d = MakeData(m);
  ImpedanceState state;
  InitialState(scenario_).Restore(m, d.get(), &state);
  ReferencePoint ref;
  ref.q = scenario_.config().initial_q_rad;
  ref.q << ref.q[0] + 0.2, ref.q[1] - 0.3, ref.q[2] + 0.1, ref.q[3] - 0.2, ref.q[4] + 0.3, ref.q[5] - 0.1, ref.q[6] + 0.2;
  ref.qd.setZero();
  ref.qdd.setZero();
  mj_step1(&m, d.get());
  const ImpedanceController unbounded(scenario_.config().controller, Vector7::Constant(1e9));
  ImpedanceState s1 = state;
  unbounded.Apply(m, d.get(), ref, &s1);
  const Vector7 tau = Eigen::Map<const Vector7>(d->qfrc_applied);
  // Joints 1, 3, 5, 7 get half their torque as limit (clipped), 2, 4, 6 twice (not clipped).
  Vector7 limits;
  for (int i = 0; i < kArmDof; ++i) {
    ASSERT_GT(std::abs(tau[i]), 1e-3) << "joint " << i + 1;
    limits[i] = std::abs(tau[i]) * (i % 2 == 0 ? 0.5 : 2.0);
  }
  const ImpedanceController bounded(scenario_.config().controller, limits);
  ImpedanceState s2 = state;
  const double ratio = bounded.Apply(m, d.get(), ref, &s2);
  for (int i = 0; i < kArmDof; ++i) {
    const double want = i % 2 == 0 ? std::copysign(limits[i], tau[i]) : tau[i];
    EXPECT_EQ(d->qfrc_applied[i], want) << "joint " << i + 1;
  }
  EXPECT_NEAR(ratio, 2.0, 1e-12);
}

// Peak overshoot (fraction of the step) of joint j for the linear closed loop
// M x'' + D x' + K x = 0 from x(0) = -step e_j, at rest. `h` > 0: as MuJoCo's Euler step
// integrates it (semi-implicit: the controller's damping acts on the velocity at the start of
// the step, the position moves with the new velocity); h = 0: the continuous system (RK4, 0.1 ms).
double PredictedOvershoot(const Matrix7& M, const Matrix7& D, const Vector7& k, int j, double step, double h) {
  const Matrix7 Minv = M.inverse();
  auto f = [&](const Vector7& x, const Vector7& v) -> Vector7 { return -Minv * (D * v + k.cwiseProduct(x)); };
  Vector7 x = Vector7::Zero(), v = Vector7::Zero();
  x[j] = -step;
  double peak = -step;
  if (h > 0) {
    for (int i = 0; i < static_cast<int>(1.5 / h); ++i) {
      v += h * f(x, v);
      x += h * v;
      peak = std::max(peak, x[j]);
    }
    return peak / step;
  }
  const double dt = 1e-4;
  for (int i = 0; i < 15000; ++i) {
    const Vector7 k1x = v, k1v = f(x, v);
    const Vector7 k2x = v + 0.5 * dt * k1v, k2v = f(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const Vector7 k3x = v + 0.5 * dt * k2v, k3v = f(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const Vector7 k4x = v + dt * k3v, k4v = f(x + dt * k3x, v + dt * k3v);
    x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    peak = std::max(peak, x[j]);
  }
  return peak / step;
}

TEST_F(ControllerSimTest, ImpedanceStepSettlesWithPredictedOvershoot) {
  const mjModel& m = scenario_.model();
  const double dt = m.opt.timestep, step = 0.1;
  const Vector7 q0 = scenario_.config().initial_q_rad;
  UniqueMjData d = MakeData(m);
  ImpedanceState c;
  const Vector7 K = scenario_.config().controller.stiffness_Nm_per_rad;
  const double zeta = scenario_.config().controller.damping_ratio;
  const double single_mode = std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));  // 4.6 % at 0.7

  // Joints 1, 4 and 7 (joint 2 would swing the peg into the fixture).
  for (int j : {0, 3, 6}) {
    Vector7 target = q0;
    target[j] += step;
    // Linearize about the target, around which the response oscillates.
    InitialState(scenario_).Restore(m, d.get(), &c);
    std::copy(target.data(), target.data() + kArmDof, d->qpos);
    mj_forward(&m, d.get());
    const Matrix7 M = RobotInertia(m, *d);
    const Matrix7 D = scenario_.controller().DesignDamping(M);
    const Reference one = MakeHold(target, dt, dt);
    ParticleSimulator sim(scenario_);
    Particle p{InitialState(scenario_), scenario_.NominalParams()};
    double peak = 0.0, late_error = 0.0;
    for (int k = 1; k <= 300; ++k) {  // 1.5 s, one step at a time
      const PropagationResult r = sim.Simulate(p, one);
      ASSERT_TRUE(r.stable());
      p.state = r.end_state;
      const double e = p.state.mj[1 + j] - q0[j];
      peak = std::max(peak, e);
      if (k * dt >= 1.0) late_error = std::max(late_error, std::abs(e - step));
    }
    const double overshoot = peak / step - 1.0;
    const double predicted = PredictedOvershoot(M, D, K, j, step, dt);
    const double continuous = PredictedOvershoot(M, D, K, j, step, 0.0);
    // The full nonlinear simulation (M(q) and D varying along the motion, bias compensation)
    // matches the linear discrete-time prediction to 0.3 % of the step.
    EXPECT_NEAR(overshoot, predicted, 0.003) << "joint " << j + 1;
    EXPECT_GT(overshoot, 0.0) << "zeta = 0.7 is underdamped";
    EXPECT_LT(late_error, 0.02 * step) << "joint " << j + 1 << " not settled within 2 % after 1 s";
    std::printf("joint %d: overshoot %.2f %% (discrete prediction %.2f %%, continuous %.2f %%, single mode %.2f %%), "
                "error after 1 s %.3f %%\n", j + 1, 100 * overshoot, 100 * predicted, 100 * continuous,
                100 * single_mode, 100 * late_error / step);
  }
}

}  // namespace
}  // namespace rcap
