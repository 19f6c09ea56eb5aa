#include "sims/bioloid/spider_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sims/bioloid/bioloid_node.h"

namespace skygraph::bioloid {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::VectorXd startPose() {
  return BioloidNode::startPose();
}

TEST(SpiderModel, TotalMassIsTheSumOfItsParts) {
  SpiderModel model;
  // The body (controller, batteries, six hip servos, plates) 0.68 kg; per leg two 65 g servo
  // brackets and a 25 g shank.
  EXPECT_NEAR(model.totalMass(), 0.68 + 6 * (2 * 0.065 + 0.025), 1e-12);
}

// A thigh (link of q3) is a solid box of the AX-12's cross-section, 70 mm long: I = m (b^2 +
// c^2) / 12 about each axis.
TEST(SpiderModel, ThighInertiaIsThatOfItsBox) {
  SpiderModel model;
  const double m = 0.065, a = 0.032, b = 0.07, c = 0.04;
  for (int joint : {2, 3, 8, 9, 14, 15}) {
    const LinkMass lm = model.linkMass(joint + 1);
    EXPECT_NEAR(lm.mass, m, 1e-12) << joint;
    EXPECT_NEAR(lm.inertia(0, 0), m * (b * b + c * c) / 12, 1e-15) << joint;
    EXPECT_NEAR(lm.inertia(1, 1), m * (a * a + c * c) / 12, 1e-15) << joint;
    EXPECT_NEAR(lm.inertia(2, 2), m * (a * a + b * b) / 12, 1e-15) << joint;
    EXPECT_NEAR(lm.inertia(0, 1), 0.0, 1e-18) << joint;
  }
}

TEST(SpiderModel, LimitsAreSkyAIs) {
  const double deg = kPi / 180;
  EXPECT_NEAR(SpiderModel::jointRange(0).lo, -45 * deg, 1e-12);
  EXPECT_NEAR(SpiderModel::jointRange(0).hi, -20 * deg, 1e-12);
  EXPECT_NEAR(SpiderModel::jointRange(4).lo, -80 * deg, 1e-12);
  EXPECT_NEAR(SpiderModel::jointRange(13).hi, 0.0, 1e-12);
  EXPECT_NEAR(SpiderModel::jointRange(17).hi, 80 * deg, 1e-12);
  EXPECT_THROW(SpiderModel::jointRange(18), std::out_of_range);
}

// A posed reset reads its angles back: the sign of every hinge is the one the coupling assumes.
TEST(SpiderModel, PosedResetReadsItsAnglesBack) {
  SpiderModel model;
  Eigen::VectorXd q(kJointCount);
  for (int j = 0; j < kJointCount; ++j) {
    const JointRange r = SpiderModel::jointRange(j);
    q[j] = r.lo + (0.2 + 0.6 * ((j * 7) % 5) / 4.0) * (r.hi - r.lo);
  }
  model.reset(q);
  const Eigen::VectorXd back = model.jointAngles();
  for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR(back[j], q[j], 1e-9) << "q" << j + 1;
}

// Positive thigh angles lift the left legs and lower the right ones: q3 = -q4 is a mirrored pose.
TEST(SpiderModel, MirroredJointsMoveMirrored) {
  SpiderModel model;
  Eigen::VectorXd q = startPose();
  q[2] = 0.4;
  q[3] = -0.4;
  model.reset(q, 0, 0, 0.05);
  const auto s = model.shapes();
  const Shape& left = s[3];  // the thighs: links of q3 and q4
  const Shape& right = s[4];
  EXPECT_NEAR(left.position.z(), right.position.z(), 1e-9);
  EXPECT_NEAR(left.position.y(), -right.position.y(), 1e-9);
  EXPECT_NEAR(left.position.x(), right.position.x(), 1e-9);
  EXPECT_GT(left.position.z(), s[kBodyLink].position.z() + 0.01);
}

TEST(SpiderModel, TargetsOutsideTheLimitsAreClampedAndTheJointsStayInside) {
  SpiderModel model;
  model.reset(startPose());
  for (int cycle = 0; cycle < 30; ++cycle) {
    const double sign = (cycle / 5) % 2 == 0 ? 1.0 : -1.0;
    model.setTargets(Eigen::VectorXd::Constant(kJointCount, 3.0 * sign));
    for (int j = 0; j < kJointCount; ++j) {
      const JointRange r = SpiderModel::jointRange(j);
      ASSERT_GE(model.targets()[j], r.lo);
      ASSERT_LE(model.targets()[j], r.hi);
    }
    model.step(0.1);
    ASSERT_FALSE(model.unstable()) << "cycle " << cycle;
    const Eigen::VectorXd q = model.jointAngles();
    for (int j = 0; j < kJointCount; ++j) {
      const JointRange r = SpiderModel::jointRange(j);
      EXPECT_GE(q[j], r.lo - 0.02) << "q" << j + 1 << " at cycle " << cycle;
      EXPECT_LE(q[j], r.hi + 0.02) << "q" << j + 1 << " at cycle " << cycle;
    }
  }
}

// The servos follow at the AX-12's speed: a 60 degree step takes at least 60/354 s.
TEST(SpiderModel, ServosMoveNoFasterThanTheAx12) {
  SpiderModel model;
  model.reset(startPose());
  Eigen::VectorXd target = startPose();
  target[6] = kPi / 4;  // q7, a middle hip, from 0 to 45 degrees
  model.setTargets(target);
  model.step(0.1);
  const double moved = model.jointAngles()[6];
  EXPECT_LE(moved, kAx12NoLoadSpeed * 0.1 + 1e-3);
  EXPECT_GT(moved, 0.3);  // and close to that speed when far from the goal
  model.step(0.4);
  EXPECT_NEAR(model.jointAngles()[6], kPi / 4, 0.03);
}

TEST(SpiderModel, StartPoseStandsStillForFiveSeconds) {
  SpiderModel model;
  model.reset(startPose());
  model.step(0.5);  // settling from 1 mm above the ground
  const Eigen::Vector3d p0 = model.bodyPosition();
  for (int cycle = 0; cycle < 50; ++cycle) {
    model.step(0.1);
    ASSERT_FALSE(model.unstable());
  }
  const Eigen::Vector3d p = model.bodyPosition();
  EXPECT_NEAR(p.z(), p0.z(), 0.002);
  EXPECT_LT((p - p0).head<2>().norm(), 0.002);
  EXPECT_GT(p.z(), 0.08);  // standing on its feet, the body clear of the ground
  EXPECT_GT(model.bodyRotation()(2, 2), std::cos(2 * kPi / 180));
  const Eigen::VectorXd q = model.jointAngles();
  for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR(q[j], startPose()[j], 0.02) << "q" << j + 1;
  EXPECT_FALSE(model.wallContact());
}

TEST(SpiderModel, IrDistanceIsTheDistanceToTheWallAlongTheSensorAxis) {
  SpiderOptions o;
  o.wall_x = 1.0;
  o.ir_max = 1.5;
  SpiderModel model(o);
  model.reset(startPose(), 0.2, 0.1, 0.001);
  // Level and facing the wall: the wall's x less the sensor's, 0.08 ahead of the body centre.
  EXPECT_NEAR(model.irDistance(), 1.0 - 0.2 - kSensorForward, 1e-9);
  // Turned by 30 degrees about z: the same depth over cos 30.
  Eigen::Isometry3d turned =
      Eigen::Translation3d(0.1, 0, 0.2) * Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitZ());
  model.reset(startPose(), turned);
  const double sensor_x = 0.1 + kSensorForward * std::cos(kPi / 6);
  EXPECT_NEAR(model.irDistance(), (1.0 - sensor_x) / std::cos(kPi / 6), 1e-9);
  EXPECT_NEAR(model.irPosition().x(), sensor_x, 1e-9);
  // Pitched nose-down by 20 degrees: the axis's x component is cos 20.
  Eigen::Isometry3d pitched =
      Eigen::Translation3d(0, 0, 0.3) * Eigen::AngleAxisd(kPi / 9, Eigen::Vector3d::UnitY());
  model.reset(startPose(), pitched);
  EXPECT_NEAR(model.irDistance(), (1.0 - kSensorForward * std::cos(kPi / 9)) / std::cos(kPi / 9),
              1e-9);
  // Far away the reading clips at the range; looking away it reads the range too.
  model.reset(startPose(), Eigen::Isometry3d(Eigen::Translation3d(-1.0, 0, 0.2)));
  EXPECT_DOUBLE_EQ(model.irDistance(), 1.5);
  model.reset(startPose(),
              Eigen::Translation3d(0, 0, 0.2) * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  EXPECT_DOUBLE_EQ(model.irDistance(), 1.5);
  // Closer than its minimum it reads the minimum.
  model.reset(startPose(),
              Eigen::Isometry3d(Eigen::Translation3d(1.0 - kSensorForward - 0.005, 0, 0.2)));
  EXPECT_DOUBLE_EQ(model.irDistance(), 0.02);
}

TEST(SpiderModel, TouchingTheWallIsReported) {
  SpiderOptions o;
  o.wall_x = 0.3;
  SpiderModel model(o);
  // The front legs reach past the sensor: 2 cm from the wall they touch it.
  model.reset(startPose(), 0.3 - kSensorForward - 0.02, 0, 0.001);
  model.step(0.1);
  EXPECT_TRUE(model.wallContact());
  model.reset(startPose(), 0.0, 0, 0.001);
  model.step(0.1);
  EXPECT_FALSE(model.wallContact());
}

TEST(SpiderModel, RefusesBadOptionsAndCommands) {
  SpiderOptions o;
  o.time_step = 0;
  EXPECT_THROW(SpiderModel{o}, std::invalid_argument);
  o = {};
  o.ir_max = o.ir_min;
  EXPECT_THROW(SpiderModel{o}, std::invalid_argument);
  SpiderModel model;
  EXPECT_THROW(model.setTargets(Eigen::VectorXd::Zero(17)), std::invalid_argument);
  EXPECT_THROW(model.reset(Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::bioloid
