// `skygraph-run bus`: bad arguments refused with the usage, a missing or busy port named, a
// scan and a torque off against the simulator.
#include <gtest/gtest.h>

#include "tests/drivers/sim_fixture.h"
#include "tests/support/cli.h"

namespace skygraph {
namespace {

using test::contains;
using test::runCli;
using test::RunningSim;

TEST(BusCli, BadArgumentsAreRefusedWithTheUsage) {
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"bus"}, "bus needs 'scan' or 'torque off'"},
      {{"bus", "spin", "--port", "/dev/x"}, "bus needs 'scan' or 'torque off', not 'spin'"},
      {{"bus", "scan"}, "bus needs --port PORT"},
      {{"bus", "scan", "--port"}, "option --port needs a value"},
      {{"bus", "scan", "--port="}, "--port needs a serial port, such as /dev/ttyUSB0"},
      {{"bus", "scan", "--port", "/dev/x", "--baud", "9600"},
       "--baud needs a baud rate from 57600 to 1000000, not '9600'"},
      {{"bus", "scan", "--port", "/dev/x", "--baud", "1e6"},
       "--baud needs a baud rate from 57600 to 1000000, not '1e6'"},
      {{"bus", "scan", "--port", "/dev/x", "--timeout", "0"},
       "--timeout needs milliseconds from 1 to 1000, not '0'"},
      {{"bus", "scan", "--port", "/dev/x", "--ids", "9-2"},
       "--ids needs FIRST-LAST within 0-253, not '9-2'"},
      {{"bus", "scan", "--port", "/dev/x", "--ids", "1-254"},
       "--ids needs FIRST-LAST within 0-253, not '1-254'"},
      {{"bus", "scan", "--port", "/dev/x", "--speed", "3"}, "unknown option '--speed' for bus"},
      {{"bus", "torque", "on", "--port", "/dev/x"}, "bus torque takes 'off'"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args.back();
    EXPECT_TRUE(contains(r.err, "skygraph-run: " + message)) << r.err;
    EXPECT_TRUE(contains(r.err, "usage:")) << r.err;
  }
}

TEST(BusCli, AMissingPortIsNamed) {
  const auto r = runCli({"bus", "scan", "--port", "/dev/ttyUSB-skygraph-none"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "skygraph-run: bus: serial port /dev/ttyUSB-skygraph-none does not exist\n");
}

TEST(BusCli, ABusyPortIsNamed) {
  RunningSim s;
  dynamixel::SerialPort held(s.path(), 1000000);
  const auto r = runCli({"bus", "torque", "off", "--port", s.path()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "skygraph-run: bus: serial port " + s.path() +
                       ": busy: another program holds it open\n");
}

TEST(BusCli, ScanListsServosTheSensorAndAlarms) {
  busim::SimOptions o;
  o.ids = {1, 2, 3, 4};
  o.sensor_id = 6;
  o.faults.overheat_id = 3;
  RunningSim s(o);
  const auto r = runCli({"bus", "scan", "--port", s.path(), "--ids", "0-8", "--timeout", "50"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, s.path() + " at 1000000 baud: 5 devices\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "   1  AX-12   512        0.0           0.00     0.0%   12.0 V"))
      << r.out;
  EXPECT_TRUE(contains(r.out,
                       "   3  AX-12   512        0.0           0.00     0.0%   12.0 V"
                       "         80 C\n      servo 3 reports overheating"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "   6  AX-S1  IR left 7, center 7, right 7")) << r.out;
  EXPECT_TRUE(contains(r.out, "torque is off on every servo")) << r.out;
}

TEST(BusCli, NoAnswerAtAWrongBaud) {
  busim::SimOptions o;
  o.baud = 57600;
  RunningSim s(o);
  const auto r = runCli({"bus", "scan", "--port", s.path(), "--ids", "1-18", "--timeout", "5"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "no servo answered on " + s.path() + " at 1000000 baud")) << r.err;
}

TEST(BusCli, TorqueOffReachesEveryServo) {
  RunningSim s;
  const auto r = runCli({"bus", "torque", "off", "--port=" + s.path(), "--baud=1000000"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "torque off sent to every servo on " + s.path() + " (broadcast, id 254)\n");
  test::Stopwatch clock;
  while (s.sim.torqueWrites().size() < 18 && clock.ms() < 1000)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const auto writes = s.sim.torqueWrites();
  ASSERT_GE(writes.size(), 18u);
  for (const auto& w : writes) EXPECT_FALSE(w.on);
}

}  // namespace
}  // namespace skygraph
