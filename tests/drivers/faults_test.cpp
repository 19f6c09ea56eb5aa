// Every fault the simulator can inject gives a clear error naming the servo, within a wall
// bound well under a second, never a hang.
#include <gtest/gtest.h>

#include "drivers/dynamixel/bus.h"
#include "tests/drivers/sim_fixture.h"

namespace skygraph::dynamixel {
namespace {

using test::contains;
using test::fastBus;
using test::RunningSim;
using test::Stopwatch;

busim::SimOptions withFaults(const busim::Faults& f) {
  busim::SimOptions o;
  o.faults = f;
  return o;
}

// The error of one read of servo `id`'s present position, and how long it took.
BusError readError(Bus& bus, std::uint8_t id, double& ms) {
  Stopwatch clock;
  try {
    bus.readWord(id, ax12::kPresentPosition);
  } catch (const BusError& e) {
    ms = clock.ms();
    return e;
  }
  ms = clock.ms();
  return BusError(BusError::Kind::kPort, -1, "no error");
}

TEST(BusFaults, AMissingServoGivesNoAnswer) {
  busim::Faults f;
  f.missing = {5};
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, fastBus());
  const auto found = bus.scan(1, 18, 20);
  EXPECT_EQ(found.size(), 17u);
  EXPECT_EQ(std::count(found.begin(), found.end(), 5), 0);
  double ms = 0;
  const BusError e = readError(bus, 5, ms);
  EXPECT_EQ(e.kind(), BusError::Kind::kNoAnswer);
  EXPECT_EQ(e.id(), 5);
  EXPECT_EQ(std::string(e.what()),
            "no answer from servo 5 within 40 ms (3 tries on " + s.path() + " at 1000000 baud)");
  EXPECT_LT(ms, 500);
  EXPECT_EQ(bus.readWord(6, ax12::kModel), 12);  // the others still answer
}

TEST(BusFaults, EveryReplyWithABadChecksum) {
  busim::Faults f;
  f.checksum_every = 1;
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, fastBus());
  double ms = 0;
  const BusError e = readError(bus, 3, ms);
  EXPECT_EQ(e.kind(), BusError::Kind::kBadReply);
  EXPECT_TRUE(contains(e.what(), "servo 3: its reply has a bad checksum (3 tries")) << e.what();
  // A broken reply is known when it arrives: no waiting out the three timeouts (120 ms) on a
  // quiet machine; the bound leaves room for a busy one.
  EXPECT_LT(ms, 500);
}

TEST(BusFaults, ARetryGetsOverAnOccasionalBadChecksum) {
  busim::Faults f;
  f.checksum_every = 2;
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, test::patientBus());
  EXPECT_TRUE(bus.ping(3, 20));                             // reply 1: good
  EXPECT_EQ(bus.readWord(3, ax12::kPresentPosition), 512);  // reply 2 bad, reply 3 good
  EXPECT_EQ(bus.stats().retries, 1u);
  const auto w = bus.takeWarnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "servo 3: its reply has a bad checksum; it answered on try 2");
}

TEST(BusFaults, LateRepliesWithinTheTimeoutAreTaken) {
  busim::Faults f;
  f.late_ms = 5;
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, test::patientBus());
  Stopwatch clock;
  EXPECT_EQ(bus.readWord(2, ax12::kPresentPosition), 512);
  EXPECT_GE(clock.ms(), 4.5);
  EXPECT_EQ(bus.stats().retries, 0u);
}

TEST(BusFaults, LateRepliesPastTheTimeoutAreNoAnswer) {
  busim::Faults f;
  f.late_ms = 300;
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, fastBus());
  double ms = 0;
  const BusError e = readError(bus, 2, ms);
  EXPECT_EQ(e.kind(), BusError::Kind::kNoAnswer);
  EXPECT_TRUE(contains(e.what(), "no answer from servo 2 within 40 ms")) << e.what();
  EXPECT_LT(ms, 400);
}

TEST(BusFaults, OverloadIsAnAlarmNamingTheServo) {
  busim::Faults f;
  f.overload_id = 4;
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, fastBus());
  double ms = 0;
  const BusError e = readError(bus, 4, ms);
  EXPECT_EQ(e.kind(), BusError::Kind::kServoAlarm);
  EXPECT_EQ(e.id(), 4);
  EXPECT_EQ(std::string(e.what()), "servo 4 reports overload: the load exceeds the maximum torque");
  EXPECT_LT(ms, 500);
  // The state read still gives the readings, with the error bits.
  const ServoState st = bus.readState(4);
  EXPECT_EQ(st.error, 0x20);
  EXPECT_EQ(st.load, 1023);
  EXPECT_EQ(bus.readState(5).error, 0);
}

TEST(BusFaults, OverheatingIsAnAlarmNamingTheServo) {
  busim::Faults f;
  f.overheat_id = 11;
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, fastBus());
  double ms = 0;
  const BusError e = readError(bus, 11, ms);
  EXPECT_EQ(e.kind(), BusError::Kind::kServoAlarm);
  EXPECT_TRUE(contains(e.what(), "servo 11 reports overheating")) << e.what();
  EXPECT_EQ(bus.readState(11).temperature, 80);
  EXPECT_LT(ms, 500);
}

TEST(BusFaults, AReplyCutShort) {
  busim::Faults f;
  f.cut_short_id = 6;
  RunningSim s(withFaults(f));
  Bus bus(s.path(), 1000000, fastBus());
  double ms = 0;
  const BusError e = readError(bus, 6, ms);
  EXPECT_EQ(e.kind(), BusError::Kind::kBadReply);
  EXPECT_TRUE(contains(e.what(), "servo 6: its reply was cut short (4 of 8 bytes in 40 ms)"))
      << e.what();
  EXPECT_LT(ms, 500);
}

TEST(BusFaults, AWrongBaudRateGivesNoAnswer) {
  busim::SimOptions o;
  o.baud = 57600;
  RunningSim s(o);
  Bus bus(s.path(), 1000000, fastBus());
  Stopwatch clock;
  EXPECT_TRUE(bus.scan(1, 18, 5).empty());
  double ms = 0;
  const BusError e = readError(bus, 1, ms);
  EXPECT_EQ(e.kind(), BusError::Kind::kNoAnswer);
  EXPECT_TRUE(contains(e.what(), "no answer from servo 1 within 40 ms (3 tries on " + s.path() +
                                     " at 1000000 baud)"))
      << e.what();
  EXPECT_LT(clock.ms(), 800);
  EXPECT_GT(s.sim.stats().garbled_bytes, 0u);
  EXPECT_EQ(s.sim.stats().packets, 0u);
}

TEST(BusFaults, TheRightBaudAfterAWrongOne) {
  busim::SimOptions o;
  o.baud = 57600;
  RunningSim s(o);
  { Bus wrong(s.path(), 1000000, fastBus()); }
  Bus right(s.path(), 57600, fastBus());
  EXPECT_TRUE(right.ping(1, 20));
}

TEST(BusFaults, TheSimulatorGoneIsAPortErrorNotAHang) {
  auto s = std::make_unique<RunningSim>();
  Stopwatch clock;
  {
    Bus bus(s->path(), 1000000, fastBus());
    EXPECT_TRUE(bus.ping(1, 40));
    s.reset();  // the other end of the line closes, as when an adapter is unplugged
    double ms = 0;
    const BusError e = readError(bus, 1, ms);
    EXPECT_EQ(e.kind(), BusError::Kind::kPort);
    EXPECT_TRUE(contains(e.what(), "the line hung up")) << e.what();
  }  // and the bus's torque off on destruction fails quietly
  EXPECT_LT(clock.ms(), 500);
}

}  // namespace
}  // namespace skygraph::dynamixel
