// The bus against the pty simulator: scan, one SYNC_WRITE of 18 goals then the positions read
// back, the state and IR reads, REG_WRITE/ACTION, errors the servos report.
#include "drivers/dynamixel/bus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "drivers/dynamixel/status_error.h"
#include "tests/drivers/sim_fixture.h"

namespace skygraph::dynamixel {
namespace {

using test::contains;
using test::fastBus;
using test::RunningSim;

constexpr double kDeg = std::numbers::pi / 180;

std::vector<std::uint8_t> spiderIds() {
  std::vector<std::uint8_t> ids;
  for (int id = 1; id <= 18; ++id) ids.push_back(static_cast<std::uint8_t>(id));
  return ids;
}

TEST(DynamixelBus, ScanFindsTheSpiderAndTheSensor) {
  RunningSim s;
  Bus bus(s.path(), 1000000, fastBus());
  std::vector<std::uint8_t> expected = spiderIds();
  expected.push_back(100);
  test::Stopwatch clock;
  std::vector<std::uint8_t> found = bus.scan(0, 20, 20);
  const auto sensor = bus.scan(98, 102, 20);
  found.insert(found.end(), sensor.begin(), sensor.end());
  EXPECT_EQ(found, expected);
  // 6 ids are silent for 20 ms each, and each scan listens 20 ms more at its end.
  EXPECT_LT(clock.ms(), 800);
  EXPECT_EQ(bus.readWord(1, ax12::kModel), ax12::kModelNumber);
  EXPECT_EQ(bus.readWord(100, axs1::kModel), axs1::kModelNumber);
}

TEST(DynamixelBus, SyncWriteOfEighteenGoalsThenReadBack) {
  RunningSim s;
  BusOptions o = fastBus();
  o.max_speed = 11.0;
  Bus bus(s.path(), 1000000, o);
  const auto ids = spiderIds();
  for (auto id : ids) bus.setTorque(id, true);
  std::vector<Goal> goals;
  std::vector<int> expected;
  for (auto id : ids) {
    const double angle = (static_cast<int>(id) - 9.5) * 4 * kDeg;
    goals.push_back({id, angle, 0});
    expected.push_back(positionFromRadians(angle));
  }
  const std::size_t sent = bus.stats().bytes_sent;
  EXPECT_TRUE(bus.syncWriteGoals(goals).empty());
  // One packet: 6 bytes of frame, address and length, 5 bytes per servo.
  EXPECT_EQ(bus.stats().bytes_sent - sent, 6u + 2 + 18 * 5);
  std::vector<int> got;
  for (int i = 0; i < 50 && got != expected; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    got = bus.readPresentPositions(ids);
  }
  EXPECT_EQ(got, expected);
  for (auto id : ids) EXPECT_EQ(bus.readWord(id, ax12::kGoalPosition), expected[id - 1]);
  EXPECT_EQ(bus.readWord(3, ax12::kMovingSpeed), movingSpeedFromRadPerSec(11.0));
}

TEST(DynamixelBus, TargetsOutsideTheJointLimitsAreClampedWithAWarning) {
  RunningSim s;
  BusOptions o = fastBus();
  o.limits = kingSpiderLimits();
  o.max_speed = 2.0;
  Bus bus(s.path(), 1000000, o);
  const auto w = bus.syncWriteGoals({{1, 0.0, 0}, {2, 30 * kDeg, 0}, {13, -0.5, 50.0}});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0],
            "joint q1 (servo 1): target 0.0 deg clamped to -20.0 deg (limits -45.0 .. -20.0)");
  EXPECT_TRUE(contains(w[1], "joint q13 (servo 13)")) << w[1];
  EXPECT_EQ(bus.stats().clamped_targets, 2u);
  EXPECT_EQ(bus.readWord(1, ax12::kGoalPosition), positionFromRadians(-20 * kDeg));
  EXPECT_EQ(bus.readWord(2, ax12::kGoalPosition), positionFromRadians(30 * kDeg));
  EXPECT_EQ(bus.readWord(13, ax12::kGoalPosition), 512);
  // The asked 50 rad/s is cut to the bus's maximum.
  EXPECT_EQ(bus.readWord(13, ax12::kMovingSpeed), movingSpeedFromRadPerSec(2.0));
}

TEST(DynamixelBus, StateAndIrReads) {
  busim::SimOptions so;
  so.ir = {0.1, 0.2, 0.4};
  RunningSim s(so);
  Bus bus(s.path(), 1000000, fastBus());
  const ServoState st = bus.readState(5);
  EXPECT_EQ(st.id, 5);
  EXPECT_EQ(st.position, 512);
  EXPECT_EQ(st.voltage, 120);
  EXPECT_EQ(st.temperature, 35);
  EXPECT_EQ(st.error, 0);
  const IrReading ir = bus.readIr();
  EXPECT_EQ(ir.left, irReadingFromDistance(0.1));
  EXPECT_EQ(ir.center, irReadingFromDistance(0.2));
  EXPECT_EQ(ir.right, irReadingFromDistance(0.4));
  EXPECT_NEAR(distanceFromIrReading(ir.center), 0.2, 0.01);
}

TEST(DynamixelBus, RegWriteWaitsForAction) {
  RunningSim s;
  Bus bus(s.path(), 1000000, fastBus());
  bus.request(regWrite(4, ax12::kGoalPosition.address, {0x00, 0x03}), 4, 0);
  EXPECT_EQ(bus.readWord(4, ax12::kGoalPosition), 512);
  EXPECT_EQ(bus.read(4, ax12::kRegistered.address, 1), Bytes{1});
  bus.send(action());
  EXPECT_EQ(bus.readWord(4, ax12::kGoalPosition), 0x300);
  // ACTION with nothing registered is an instruction error, named.
  try {
    bus.request(action(4), 4, 0);
    FAIL() << "no error";
  } catch (const BusError& e) {
    EXPECT_EQ(e.kind(), BusError::Kind::kServoAlarm);
    EXPECT_TRUE(contains(e.what(), "servo 4 reports instruction error")) << e.what();
  }
}

TEST(DynamixelBus, ResetRestoresTheFactoryTable) {
  RunningSim s;
  Bus bus(s.path(), 1000000, fastBus());
  bus.write(6, ax12::kCwAngleLimit.address, {0x00, 0x01});
  EXPECT_EQ(bus.readWord(6, ax12::kCwAngleLimit), 256);
  bus.request(reset(6), 6, 0);
  EXPECT_EQ(bus.readWord(6, ax12::kCwAngleLimit), 0);
}

TEST(DynamixelBus, ErrorsTheServoReportsAreNamed) {
  RunningSim s;
  Bus bus(s.path(), 1000000, fastBus());
  // A goal past the servo's own CCW angle limit.
  bus.write(7, ax12::kCcwAngleLimit.address, {0x00, 0x02});
  try {
    bus.write(7, ax12::kGoalPosition.address, {0x00, 0x03});
    FAIL() << "no error";
  } catch (const BusError& e) {
    EXPECT_EQ(e.kind(), BusError::Kind::kServoAlarm);
    EXPECT_EQ(e.id(), 7);
    EXPECT_TRUE(contains(e.what(), "servo 7 reports angle limit error")) << e.what();
  }
  // A read past the end of the table.
  try {
    bus.read(8, 45, 10);
    FAIL() << "no error";
  } catch (const BusError& e) {
    EXPECT_TRUE(contains(e.what(), "servo 8 reports range error")) << e.what();
  }
  // A packet that reaches the servo with a bad checksum: it says so, the bus sends it again
  // and gives up after its retries.
  Bytes broken = ping(9);
  broken.back() ^= 0x01;
  test::Stopwatch clock;
  try {
    bus.request(broken, 9, 0);
    FAIL() << "no error";
  } catch (const BusError& e) {
    EXPECT_EQ(e.kind(), BusError::Kind::kBadReply);
    EXPECT_TRUE(contains(e.what(), "servo 9 reports checksum error")) << e.what();
  }
  EXPECT_LT(clock.ms(), 500);
}

}  // namespace
}  // namespace skygraph::dynamixel
