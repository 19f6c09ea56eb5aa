// The serial port: a missing or busy port refused naming its path, the baud rate set as a
// number (1,000,000 included), reads that end at their timeout.
#include "drivers/dynamixel/serial_port.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include "drivers/busim/pty.h"
#include "tests/drivers/sim_fixture.h"

namespace skygraph::dynamixel {
namespace {

using test::contains;

std::string openError(const std::string& path, int baud) {
  try {
    SerialPort p(path, baud);
  } catch (const SerialError& e) {
    return e.what();
  }
  return "";
}

TEST(SerialPort, AMissingPortIsRefusedByName) {
  EXPECT_EQ(openError("/dev/ttyUSB-skygraph-none", 1000000),
            "serial port /dev/ttyUSB-skygraph-none does not exist");
}

TEST(SerialPort, AFileThatIsNoTerminalIsRefused) {
  const std::string e = openError("/dev/null", 57600);
  EXPECT_TRUE(contains(e, "/dev/null")) << e;
  EXPECT_TRUE(contains(e, "not a terminal")) << e;
}

TEST(SerialPort, ABaudOutsideTheRangeIsRefused) {
  busim::Pty pty;
  const std::string e = openError(pty.slavePath(), 9600);
  EXPECT_TRUE(contains(e, pty.slavePath()) && contains(e, "baud rate 9600")) << e;
}

TEST(SerialPort, ABusyPortIsRefusedByName) {
  busim::Pty pty;
  SerialPort first(pty.slavePath(), 1000000);
  const std::string e = openError(pty.slavePath(), 1000000);
  EXPECT_EQ(e, "serial port " + pty.slavePath() + ": busy: another program holds it open");
}

TEST(SerialPort, ThePortIsFreeAgainWhenClosed) {
  busim::Pty pty;
  { SerialPort first(pty.slavePath(), 1000000); }
  EXPECT_EQ(openError(pty.slavePath(), 1000000), "");
}

TEST(SerialPort, SetsEveryBaudAsANumber) {
  busim::Pty pty;
  for (int baud : {57600, 115200, 117647, 500000, 1000000}) {
    SerialPort port(pty.slavePath(), baud);
    int line = 0;
    ASSERT_TRUE(lineBaud(pty.slave(), line));
    EXPECT_EQ(line, baud);
  }
}

TEST(SerialPort, AReadEndsAtItsTimeout) {
  busim::Pty pty;
  SerialPort port(pty.slavePath(), 1000000);
  std::uint8_t buf[16];
  test::Stopwatch clock;
  EXPECT_EQ(port.read(buf, sizeof buf, 30), 0u);
  EXPECT_GE(clock.ms(), 29);
  EXPECT_LT(clock.ms(), 300);
}

TEST(SerialPort, BytesGoBothWaysRaw) {
  busim::Pty pty;
  SerialPort port(pty.slavePath(), 1000000);
  // Bytes a cooked terminal would change: CR, ^C, ^S, 0xFF.
  const Bytes out{0x0D, 0x03, 0x13, 0xFF, 0x0A, 0x00};
  port.write(out);
  std::uint8_t buf[16];
  pollfd p{pty.master(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 500), 1);
  ASSERT_EQ(::read(pty.master(), buf, sizeof buf), static_cast<ssize_t>(out.size()));
  EXPECT_EQ(Bytes(buf, buf + out.size()), out);
  ASSERT_EQ(::write(pty.master(), out.data(), out.size()), static_cast<ssize_t>(out.size()));
  std::size_t got = 0;
  while (got < out.size()) {
    const std::size_t n = port.read(buf + got, sizeof buf - got, 500);
    ASSERT_GT(n, 0u);
    got += n;
  }
  EXPECT_EQ(Bytes(buf, buf + got), out);
}

}  // namespace
}  // namespace skygraph::dynamixel
