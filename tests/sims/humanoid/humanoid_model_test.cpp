#include "sims/humanoid/humanoid_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace skygraph::humanoid {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStandingRoot = 0.242095;

double lowestPoint(const std::vector<Shape>& shapes) {
  double low = std::numeric_limits<double>::infinity();
  for (const Shape& s : shapes) {
    switch (s.kind) {
      case Shape::Kind::sphere:
        low = std::min(low, s.position.z() - s.size.x());
        break;
      case Shape::Kind::capsule: {
        const Eigen::Vector3d axis = s.rotation.col(2);
        low = std::min(low, s.position.z() - std::abs(axis.z()) * 0.5 * s.size.y() - s.size.x());
        break;
      }
      case Shape::Kind::box: {
        const Eigen::Vector3d half = 0.5 * s.size;
        low = std::min(low, s.position.z() - s.rotation.row(2).cwiseAbs().dot(half));
        break;
      }
    }
  }
  return low;
}

TEST(HumanoidModel, TotalMassIs1200Grams) {
  HumanoidModel model;
  EXPECT_NEAR(model.totalMass(), 1.2, 1.2e-9);
}

// humanoid01.md: a capsule's listed length is tip to tip, so ODE's cylinder part is length - 2r
// (a thigh's 0.05799 - 2 x 0.018575 = 0.02084), in the geometry and in the mass.
TEST(HumanoidModel, CapsuleLengthsAreTipToTip) {
  HumanoidModel model;
  const auto shapes = model.shapes();
  const struct {
    int link;
    double listed, radius;
  } capsules[] = {{2, 0.02961, 0.012},   {3, 0.0595, 0.012},    {4, 0.07227, 0.012},
                  {9, 0.05799, 0.018575}, {10, 0.05748, 0.018575}, {5, 0.02961, 0.012},
                  {14, 0.05799, 0.018575}};
  for (const auto& c : capsules) {
    ASSERT_EQ(shapes[c.link].kind, Shape::Kind::capsule) << c.link;
    EXPECT_NEAR(shapes[c.link].size.x(), c.radius, 1e-12) << c.link;
    EXPECT_NEAR(shapes[c.link].size.y(), c.listed - 2 * c.radius, 1e-12) << c.link;
  }
  EXPECT_NEAR(shapes[9].size.y(), 0.02084, 1e-9);
}

// The thigh's inertia against the solid capsule's formula, worked here by hand: a cylinder of
// length L and two hemispheres of radius r with the link's mass (0.06784 scaled to the 1.2 kg
// robot) spread at one density.
TEST(HumanoidModel, ThighInertiaIsThatOfItsCapsule) {
  HumanoidModel model;
  const double m = 0.06784 * 1.2 / 0.7397, r = 0.018575, L = 0.05799 - 2 * r;
  const double v_cyl = kPi * r * r * L, v_sph = 4.0 / 3.0 * kPi * r * r * r;
  const double m_cyl = m * v_cyl / (v_cyl + v_sph), m_sph = m - m_cyl;
  // About the axis; across it, each hemisphere's centre of mass sits 3r/8 past the cylinder's end.
  const double axial = m_cyl * r * r / 2 + m_sph * 2 * r * r / 5;
  const double across = m_cyl * (r * r / 4 + L * L / 12) +
                        m_sph * (0.4 * r * r + 0.375 * r * L + 0.25 * L * L);
  for (int link : {9, 14}) {
    const LinkMass lm = model.linkMass(link);
    EXPECT_NEAR(lm.mass, m, 1e-12);
    EXPECT_NEAR(lm.inertia(2, 2), axial, 1e-12 * axial) << link;  // the capsule's axis is z
    EXPECT_NEAR(lm.inertia(0, 0), across, 1e-9 * across) << link;
    EXPECT_NEAR(lm.inertia(1, 1), across, 1e-9 * across) << link;
  }
  // What the listed length as the cylinder gave: a third more transverse inertia at least.
  const double long_l = 0.05799, long_cyl = kPi * r * r * long_l;
  const double lc = m * long_cyl / (long_cyl + v_sph), ls = m - lc;
  const double too_long = lc * (r * r / 4 + long_l * long_l / 12) +
                          ls * (0.4 * r * r + 0.375 * r * long_l + 0.25 * long_l * long_l);
  EXPECT_GT(too_long / across, 1.8);
}

TEST(HumanoidModel, JointRangesMatchTheModel) {
  const double lo[kJointCount] = {-0.5, -0.5, -0.99,   -0.5, -0.5, -1.0 / 12, -0.5, -0.5, -0.5,
                                  -0.78, -1,  -1,      -1.0 / 9, -0.5, -0.78, -1,   -1};
  const double hi[kJointCount] = {0.5,      0.99, 1.0 / 12, 0.5, 0.99,     0.99, 0.5, 1.0 / 9, 0.5,
                                  1.0 / 18, 1,    1,        0.5, 0.5,      1.0 / 18, 1, 1};
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_NEAR(HumanoidModel::jointRange(j).lo, lo[j] * kPi, 1e-12) << "joint " << j;
    EXPECT_NEAR(HumanoidModel::jointRange(j).hi, hi[j] * kPi, 1e-12) << "joint " << j;
  }
  EXPECT_THROW(HumanoidModel::jointRange(kJointCount), std::out_of_range);
}

TEST(HumanoidModel, StandingPoseStartsOnTheGround) {
  HumanoidModel model;
  const Eigen::VectorXd x = model.state();
  ASSERT_EQ(x.size(), kStateDim);
  EXPECT_NEAR(x[2], kStandingRoot, 1e-12);
  EXPECT_NEAR(x[3], 1.0, 1e-12);
  EXPECT_TRUE(model.jointAngles().isZero(1e-12));
  const auto shapes = model.shapes();
  ASSERT_EQ(shapes.size(), static_cast<size_t>(kLinkCount));
  // The soles are the lowest points and rest exactly on z = 0.
  EXPECT_NEAR(lowestPoint(shapes), 0.0, 1e-9);
  EXPECT_NEAR(shapes[12].position.z() - 0.5 * shapes[12].size.z(), 0.0, 1e-9);
  EXPECT_NEAR(shapes[17].position.z() - 0.5 * shapes[17].size.z(), 0.0, 1e-9);
  // Height of the thesis robot: top of the head at 0.328 m.
  EXPECT_NEAR(shapes[1].position.z() + 0.5 * shapes[1].size.z(), 0.328, 5e-4);
  // Left/right symmetry of the layout.
  const std::pair<int, int> mirror[] = {{2, 5}, {3, 6}, {4, 7}, {8, 13}, {9, 14},
                                        {10, 15}, {11, 16}, {12, 17}};
  for (auto [l, r] : mirror) {
    EXPECT_NEAR(shapes[l].position.y(), -shapes[r].position.y(), 1e-12);
    EXPECT_GT(shapes[l].position.y(), 0.0);
  }
}

// Both steppers hold the standing pose for 5 s.
TEST(HumanoidModel, StandingIsStableForFiveSeconds) {
  for (bool quick : {false, true}) {
    HumanoidOptions o;
    o.quick_step = quick;
    HumanoidModel model(o);
    const double z0 = model.bodyHeight();
    double z_min = z0, z_max = z0;
    bool touched = false;
    for (int k = 0; k < 1000; ++k) {
      model.step(0.005);
      z_min = std::min(z_min, model.bodyHeight());
      z_max = std::max(z_max, model.bodyHeight());
      touched = touched || model.bodyContact() || model.headContact();
      ASSERT_FALSE(model.unstable()) << "t = " << model.time();
    }
    const Eigen::VectorXd x = model.state();
    std::printf("%s stepper, standing 5 s: body z range [%.6f, %.6f] (start %.6f), xy drift "
                "%.2e m, max |q| %.2e rad\n",
                quick ? "quick" : "exact", z_min, z_max, z0, x.head<2>().norm(),
                model.jointAngles().cwiseAbs().maxCoeff());
    EXPECT_NEAR(model.time(), 5.0, 1e-9);
    EXPECT_GT(z_min, z0 - 0.005) << quick;
    EXPECT_LT(z_max, z0 + 0.001) << quick;
    EXPECT_LT(x.head<2>().norm(), 0.005) << quick;
    EXPECT_NEAR(x[3], 1.0, 1e-3) << quick;
    EXPECT_FALSE(touched) << quick;
  }
}

TEST(HumanoidModel, LyingOnTheBackTouchesTheBody) {
  HumanoidModel model;
  // Rotated -90 degrees about y the front faces up; the heels (0.05 m behind the ankle) are the
  // lowest points, so lift by just over that.
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  placement.rotate(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
  placement.pretranslate(Eigen::Vector3d(0, 0, 0.0505));
  model.reset(placement);
  EXPECT_GT(lowestPoint(model.shapes()), 0.0);
  bool touched = false;
  for (int k = 0; k < 200 && !touched; ++k) {
    model.step(0.005);
    touched = model.bodyContact();
  }
  EXPECT_TRUE(touched);
  EXPECT_FALSE(model.unstable());
  EXPECT_LT(model.bodyHeight(), 0.05);
}

// SkyAI's contact filter, 10 Hz and Q 0.8 at the 0.2 ms step: a second-order system with
// zeta = 1 / (2 Q) = 0.625, so a step overshoots by exp(-pi zeta / sqrt(1 - zeta^2)) = 8.1%
// and passes the 0.1 threshold after about 8 ms; a touch of 1 ms stays far below it.
TEST(HumanoidModel, ContactFilterOfSkyAI) {
  const double dt = 0.0002, zeta = 1 / (2 * 0.8);
  LowPass2 f(10, 0.8, dt);
  double peak = 0, crossed = -1, y = 0;
  for (int k = 0; k < 5000; ++k) {
    y = f.step(1.0);
    peak = std::max(peak, y);
    if (crossed < 0 && y > 0.1) crossed = (k + 1) * dt;
  }
  EXPECT_NEAR(y, 1.0, 1e-6) << "unit gain at rest";
  EXPECT_NEAR(peak - 1, std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta)), 2e-3);
  EXPECT_GT(crossed, 0.007);
  EXPECT_LT(crossed, 0.009);
  f.reset();
  double pulse = 0;
  for (int k = 0; k < 2000; ++k) pulse = std::max(pulse, f.step(k < 5 ? 1.0 : 0.0));
  EXPECT_LT(pulse, 0.05) << "a 1 ms touch is no contact";
  EXPECT_GT(pulse, 0.0);
}

// The filtered contacts see a body lying on the ground as the raw ones do, at least 8 ms later.
TEST(HumanoidModel, FilteredContactsSeeABodyOnTheGround) {
  int firsts[2] = {-1, -1};
  for (bool filtered : {false, true}) {
    HumanoidOptions o;
    o.filter_contacts = filtered;
    HumanoidModel model(o);
    Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
    placement.rotate(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));
    placement.pretranslate(Eigen::Vector3d(0, 0, 0.0505));
    model.reset(placement);
    int first = -1;
    for (int k = 0; k < 400 && first < 0; ++k) {
      model.step(0.001);
      if (model.bodyContact()) first = k;
    }
    ASSERT_GE(first, 0) << filtered;
    std::printf("%s contacts: the body touches after %d ms\n", filtered ? "filtered" : "raw", first + 1);
    // Lying still, it keeps touching.
    model.step(0.2);
    model.step(0.001);
    EXPECT_TRUE(model.bodyContact()) << filtered;
    firsts[filtered] = first;
  }
  // No sooner than the filter's 8 ms rise (1 ms steps here); later while the first touches do
  // not hold (12 ms measured with the exact stepper, 9 with quickstep).
  EXPECT_GE(firsts[1] - firsts[0], 7);
  EXPECT_LE(firsts[1] - firsts[0], 15);
}

// A posed reset puts every joint at its angle (read back through ODE's hinges), keeps the
// links joined (each hinge anchor where both its bodies put it) and holds the pose.
TEST(HumanoidModel, PosedResetPutsEveryJointAtItsAngle) {
  HumanoidModel model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kJointCount);
  // SkyAI's 4-DoF lying pose (humanoid01.md) and a little of every other joint.
  q[1] = q[4] = 2.596;
  q[3] = q[6] = 0.432;
  q[9] = q[14] = -0.647;
  q[10] = q[15] = 0.199;
  q[0] = 0.3;
  q[2] = -0.4;
  q[5] = 0.4;
  q[7] = -0.2;
  q[12] = 0.2;
  q[8] = 0.5;
  q[11] = 0.1;
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  placement.translate(Eigen::Vector3d(0, 0, 0.5));  // in the air, clear of the ground
  model.reset(placement, q);
  EXPECT_TRUE(model.jointAngles().isApprox(q, 1e-9)) << model.jointAngles().transpose();
  EXPECT_TRUE(model.jointVelocities().isZero(1e-12));
  const double z0 = model.bodyHeight();
  model.step(0.05);
  // Falling freely for 50 ms, it holds the pose (its PD targets are the pose).
  EXPECT_NEAR(model.bodyHeight(), z0 - 0.5 * 9.8 * 0.05 * 0.05, 2e-3);
  EXPECT_LT((model.jointAngles() - q).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_FALSE(model.unstable());
}

TEST(HumanoidModel, TiltedBackwardFallsOver) {
  HumanoidModel model;
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  placement.rotate(Eigen::AngleAxisd(-0.35, Eigen::Vector3d::UnitY()));
  model.reset(placement);
  // The tilt pushes the toes below ground; lift so the robot starts clear of it.
  placement.pretranslate(Eigen::Vector3d(0, 0, 0.001 - lowestPoint(model.shapes())));
  model.reset(placement);
  bool touched = false;
  for (int k = 0; k < 600 && !touched; ++k) {
    model.step(0.005);
    touched = model.bodyContact() || model.headContact();
    ASSERT_FALSE(model.unstable());
  }
  EXPECT_TRUE(touched) << "t = " << model.time();
  EXPECT_LT(model.bodyHeight(), 0.1);
}

TEST(HumanoidModel, JointStopsHold) {
  HumanoidModel model;
  // The head yaw and the elbows can swing freely without unbalancing the robot.
  const int joints[] = {0, 3, 6};
  Eigen::VectorXd target = Eigen::VectorXd::Zero(kJointCount);
  for (int j : joints) target[j] = HumanoidModel::jointRange(j).hi + 1.0;
  model.setTargets(target);
  model.step(2.0);
  for (int j : joints) {
    const double q = model.jointAngles()[j];
    EXPECT_NEAR(q, HumanoidModel::jointRange(j).hi, 0.05) << "joint " << j;
  }
  for (int j : joints) target[j] = HumanoidModel::jointRange(j).lo - 1.0;
  model.setTargets(target);
  model.step(2.0);
  for (int j : joints) {
    const double q = model.jointAngles()[j];
    EXPECT_NEAR(q, HumanoidModel::jointRange(j).lo, 0.05) << "joint " << j;
  }
  EXPECT_FALSE(model.unstable());
}

TEST(HumanoidModel, StopsNearHalfATurnHoldWithoutWrapping) {
  // The shoulders' pitch stops at 0.99 pi and the shoulder rolls' at -0.99 pi, a hair from where
  // ODE's hinge angle wraps. Servoed past them for 2 s while the other joints swing, each holds
  // at its stop and the simulation stays sound (before the hinges measured from the middle of
  // their ranges, the shoulders wrapped and the solver flung the arms round).
  HumanoidModel model;
  Eigen::VectorXd target = Eigen::VectorXd::Zero(kJointCount);
  target[1] = target[4] = 4.0;   // J1, J4: hi 0.99 pi
  target[2] = -4.0;              // J2: lo -0.99 pi
  target[5] = 4.0;               // J5: hi 0.99 pi
  model.setTargets(target);
  double worst = 0;
  for (int k = 0; k < 400; ++k) {
    model.step(0.005);
    ASSERT_FALSE(model.unstable()) << "t = " << model.time();
    const Eigen::VectorXd q = model.jointAngles();
    for (int j : {1, 4, 5}) worst = std::max(worst, q[j] - HumanoidModel::jointRange(j).hi);
    worst = std::max(worst, HumanoidModel::jointRange(2).lo - q[2]);
  }
  const Eigen::VectorXd q = model.jointAngles();
  for (int j : {1, 4, 5}) EXPECT_NEAR(q[j], HumanoidModel::jointRange(j).hi, 0.05) << j;
  EXPECT_NEAR(q[2], HumanoidModel::jointRange(2).lo, 0.05);
  std::printf("stops at +-0.99 pi: worst overshoot %.4f rad\n", worst);
  EXPECT_LT(worst, 0.1);
}

TEST(HumanoidModel, PdTracksAReachableTarget) {
  HumanoidModel model;
  Eigen::VectorXd target = Eigen::VectorXd::Zero(kJointCount);
  target[0] = 0.4;
  model.setTargets(target);
  model.step(1.0);
  EXPECT_NEAR(model.jointAngles()[0], 0.4, 0.02);
}

TEST(HumanoidModel, MirroredRollCommandsGiveAMirroredPose) {
  HumanoidModel model;
  const auto before = model.shapes();
  // The ranges (J2 [-0.99, 1/12] pi, J5 [-1/12, 0.99] pi) say the left arm abducts with negative
  // and the right arm with positive angles.
  Eigen::VectorXd target = Eigen::VectorXd::Zero(kJointCount);
  target[2] = -0.5;
  target[5] = 0.5;
  model.setTargets(target);
  model.step(1.0);
  const auto after = model.shapes();
  EXPECT_GT(after[4].position.y(), before[4].position.y() + 0.02);
  EXPECT_LT(after[7].position.y(), before[7].position.y() - 0.02);
  EXPECT_NEAR(after[4].position.y(), -after[7].position.y(), 2e-3);
  EXPECT_NEAR(after[4].position.z(), after[7].position.z(), 2e-3);
}

TEST(HumanoidModel, HugeDirectTorqueIsClippedAndNeverReachesNaN) {
  // Clipped to 1.029 Nm on every joint at once, the lightest links spin fast against their stops;
  // the stops hold (they sit far from ODE's angle wrap) and the state stays finite.
  HumanoidModel model;
  model.setTorques(Eigen::VectorXd::Constant(kJointCount, 1e6));
  for (int i = 0; i < 20; ++i) {
    model.step(0.1);
    ASSERT_TRUE(model.state().allFinite()) << "at t = " << model.time();
  }
  EXPECT_FALSE(model.unstable());
}

TEST(HumanoidModel, UnclippedHugeTorqueIsFlaggedWithoutNaN) {
  HumanoidOptions o;
  o.clip_direct_torques = false;
  HumanoidModel model(o);
  model.setTorques(Eigen::VectorXd::Constant(kJointCount, 1e6));
  model.step(0.5);
  EXPECT_TRUE(model.unstable());
  const double t = model.time();
  model.step(0.5);
  EXPECT_EQ(model.time(), t) << "an unstable model must stop stepping";
  model.reset();
  EXPECT_FALSE(model.unstable());
  EXPECT_TRUE(model.state().allFinite());
}

TEST(HumanoidModel, NonFiniteCommandsDoNotPoisonTheSimulation) {
  HumanoidModel model;
  model.setTargets(Eigen::VectorXd::Constant(kJointCount, std::nan("")));
  model.step(0.1);
  EXPECT_TRUE(model.state().allFinite());
  EXPECT_THROW(model.setTargets(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(HumanoidModel, ResetRestoresTheStandingState) {
  HumanoidModel model;
  const Eigen::VectorXd x0 = model.state();
  Eigen::VectorXd target = Eigen::VectorXd::Zero(kJointCount);
  target[1] = 1.0;
  model.setTargets(target);
  model.step(0.5);
  model.reset();
  EXPECT_TRUE(model.state().isApprox(x0, 1e-12));
  EXPECT_EQ(model.time(), 0.0);
}

// Its speed is bench_humanoid's (the "bare HumanoidModel" table); here only that two seconds
// lying still stay stable on both steppers.
TEST(HumanoidModel, TwoSecondsStayStableOnBothSteppers) {
  for (bool quick : {true, false}) {
    HumanoidOptions o;
    o.quick_step = quick;
    HumanoidModel model(o);
    model.step(2.0);
    EXPECT_FALSE(model.unstable()) << (quick ? "quick" : "exact");
    EXPECT_NEAR(model.time(), 2.0, 1e-9);
  }
}

}  // namespace
}  // namespace skygraph::humanoid
