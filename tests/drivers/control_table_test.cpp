// The AX-12's units: 0..1023 over 300 degrees with 512 at 0 rad, both ways, clamped; speed,
// load and the IR model.
#include "drivers/dynamixel/control_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "drivers/dynamixel/joint_limits.h"

namespace skygraph::dynamixel {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(ControlTable, AddressesOfTheAx12AndAxS1) {
  EXPECT_EQ(ax12::kTorqueEnable.address, 24);
  EXPECT_EQ(ax12::kGoalPosition.address, 30);
  EXPECT_EQ(ax12::kMovingSpeed.address, 32);
  EXPECT_EQ(ax12::kPresentPosition.address, 36);
  EXPECT_EQ(ax12::kPresentSpeed.address, 38);
  EXPECT_EQ(ax12::kPresentLoad.address, 40);
  EXPECT_EQ(ax12::kPresentVoltage.address, 42);
  EXPECT_EQ(ax12::kPresentTemperature.address, 43);
  EXPECT_EQ(axs1::kIrLeft.address, 26);
  EXPECT_EQ(axs1::kIrCenter.address, 27);
  EXPECT_EQ(axs1::kIrRight.address, 28);
}

TEST(ControlTable, PositionsAndRadians) {
  EXPECT_EQ(positionFromRadians(0), 512);
  EXPECT_DOUBLE_EQ(radiansFromPosition(512), 0);
  // One step is 300/1023 degrees: 90 degrees is 306.9 steps from the centre.
  EXPECT_EQ(positionFromRadians(90 * kDeg), 819);
  EXPECT_EQ(positionFromRadians(-90 * kDeg), 205);
  EXPECT_NEAR(radiansFromPosition(1023), 149.853 * kDeg, 1e-4);
  EXPECT_NEAR(radiansFromPosition(0), -150.147 * kDeg, 1e-4);
  for (int p = 0; p <= 1023; ++p) EXPECT_EQ(positionFromRadians(radiansFromPosition(p)), p);
}

TEST(ControlTable, PositionsAreClamped) {
  bool clamped = false;
  EXPECT_EQ(positionFromRadians(2.7, &clamped), 1023);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(positionFromRadians(-2.7, &clamped), 0);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(positionFromRadians(std::nan(""), &clamped), 512);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(positionFromRadians(0.3, &clamped), 571);
  EXPECT_FALSE(clamped);
  EXPECT_DOUBLE_EQ(radiansFromPosition(5000), radiansFromPosition(1023));
  EXPECT_DOUBLE_EQ(radiansFromPosition(-3), radiansFromPosition(0));
}

TEST(ControlTable, SpeedsLoadsAndVoltage) {
  // 1023 steps of 0.111 rpm: 11.89 rad/s.
  EXPECT_NEAR(radPerSecFromMovingSpeed(1023), 11.892, 1e-3);
  EXPECT_NEAR(radPerSecFromMovingSpeed(0), radPerSecFromMovingSpeed(1023), 1e-12);
  EXPECT_EQ(movingSpeedFromRadPerSec(0), 1);  // never 0, the uncontrolled top speed
  EXPECT_EQ(movingSpeedFromRadPerSec(100), 1023);
  EXPECT_EQ(movingSpeedFromRadPerSec(radPerSecFromMovingSpeed(300)), 300);
  EXPECT_EQ(presentSpeedFromRadPerSec(-radPerSecFromMovingSpeed(100)), 100 | 1024);
  EXPECT_NEAR(radPerSecFromPresentSpeed(100 | 1024), -radPerSecFromMovingSpeed(100), 1e-12);
  EXPECT_DOUBLE_EQ(loadFromPresentLoad(1023), 1.0);
  EXPECT_DOUBLE_EQ(loadFromPresentLoad(1023 | 1024), -1.0);
  EXPECT_EQ(presentLoadFromLoad(-0.5), 512 | 1024);
  EXPECT_DOUBLE_EQ(voltsFromPresentVoltage(96), 9.6);
}

TEST(ControlTable, IrModelRoundTrip) {
  EXPECT_EQ(irReadingFromDistance(0.05), 255);
  EXPECT_EQ(irReadingFromDistance(0.01), 255);
  EXPECT_EQ(irReadingFromDistance(0.1), 64);
  EXPECT_NEAR(distanceFromIrReading(irReadingFromDistance(0.2)), 0.2, 0.01);
  EXPECT_TRUE(std::isinf(distanceFromIrReading(0)));
}

TEST(JointLimits, KingSpiderTargetsAreClampedNamingTheJoint) {
  const JointLimits limits = kingSpiderLimits();
  ASSERT_EQ(limits.all().size(), 18u);
  std::string w;
  EXPECT_DOUBLE_EQ(limits.clamp(1, -30 * kDeg, w), -30 * kDeg);
  EXPECT_EQ(w, "");
  EXPECT_DOUBLE_EQ(limits.clamp(1, 0, w), -20 * kDeg);
  EXPECT_EQ(w, "joint q1 (servo 1): target 0.0 deg clamped to -20.0 deg (limits -45.0 .. -20.0)");
  EXPECT_DOUBLE_EQ(limits.clamp(14, 10 * kDeg, w), 0);
  EXPECT_NE(w.find("joint q14 (servo 14)"), std::string::npos);
  EXPECT_DOUBLE_EQ(limits.clamp(5, std::nan(""), w), 5 * kDeg);
  EXPECT_NE(w.find("not a number"), std::string::npos);
  // A servo with no joint listed keeps the AX-12's own range.
  EXPECT_DOUBLE_EQ(limits.clamp(40, 3.0, w), 150 * kDeg);
  EXPECT_NE(w.find("servo 40"), std::string::npos);
}

TEST(JointLimits, ATargetOnItsLimitWithRoundingIsHeldWithoutAWarning) {
  const JointLimits limits = kingSpiderLimits();
  std::string w;
  const double limit = limits.find(1)->max_rad;
  EXPECT_EQ(limits.clamp(1, limit + 1e-15, w), limit);
  EXPECT_EQ(w, "");
  EXPECT_EQ(limits.clamp(1, limit + 1e-6, w), limit);  // beyond round-off: a clamp
  EXPECT_NE(w.find("joint q1 (servo 1)"), std::string::npos);
}

TEST(JointLimits, RefusesContradictions) {
  EXPECT_THROW(JointLimits({{1, "a", 0.5, 0.1}}), std::invalid_argument);
  EXPECT_THROW(JointLimits({{1, "a", 0, 1}, {1, "b", 0, 1}}), std::invalid_argument);
}

}  // namespace
}  // namespace skygraph::dynamixel
