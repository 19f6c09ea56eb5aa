// skygraph-busim as a program: it prints (or writes) its pty's path, answers a driver there,
// stops on SIGTERM, and refuses bad options.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "drivers/dynamixel/bus.h"
#include "tests/drivers/sim_fixture.h"
#include "tests/support/cli.h"

namespace skygraph {
namespace {

using test::contains;

struct Child {
  pid_t pid = -1;
  int out = -1;  // its stdout
  int err = -1;  // its stderr
};

Child startBusim(const std::vector<std::string>& args) {
  int out[2], err[2];
  if (::pipe(out) != 0 || ::pipe(err) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    std::vector<char*> argv{const_cast<char*>(SKYGRAPH_BUSIM_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  return {pid, out[0], err[0]};
}

// What `fd` gives within `ms`, up to its end or a newline when `line`.
std::string readFor(int fd, int ms, bool line) {
  std::string s;
  test::Stopwatch clock;
  char c;
  while (clock.ms() < ms) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) != 1) continue;
    if (::read(fd, &c, 1) != 1) break;
    if (line && c == '\n') break;
    s += c;
  }
  return s;
}

int stop(Child& c) {
  ::kill(c.pid, SIGTERM);
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  ::close(c.out);
  ::close(c.err);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(BusimProgram, PrintsItsPathAndAnswersThere) {
  Child c = startBusim({"--servos", "4", "--no-sensor", "--missing", "2"});
  const std::string path = readFor(c.out, 2000, true);
  ASSERT_EQ(path.rfind("/dev/pts/", 0), 0u) << path;
  {
    dynamixel::Bus bus(path, 1000000, test::fastBus());
    EXPECT_EQ(bus.scan(0, 6, 20), (std::vector<std::uint8_t>{1, 3, 4}));
  }
  EXPECT_EQ(stop(c), 0);
}

TEST(BusimProgram, WritesItsPathToAFile) {
  const auto dir = test::freshDirOfThisTest("busim");
  const std::string file = (dir / "pty").string();
  Child c = startBusim({"--path-file", file, "--baud", "57600"});
  test::Stopwatch clock;
  while (!std::filesystem::exists(file) && clock.ms() < 2000)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::string path = test::readText(file);
  ASSERT_FALSE(path.empty());
  path.pop_back();  // the newline
  {
    dynamixel::Bus bus(path, 57600, test::fastBus());
    EXPECT_TRUE(bus.ping(18, 40));
    EXPECT_TRUE(bus.ping(100, 40));
  }
  EXPECT_EQ(stop(c), 0);
  std::filesystem::remove_all(dir);
}

TEST(BusimProgram, RefusesBadOptions) {
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--baud", "2000000"}, "--baud needs a baud rate from 57600 to 1000000, not '2000000'"},
      {{"--ids", "3-1"}, "--ids needs ids 0..253 and ranges such as 1-18,20, not '3-1'"},
      {{"--late"}, "option --late needs a value"},
      {{"--checksum-every", "0"}, "--checksum-every needs a whole number >= 1, not '0'"},
      {{"--ir-distance", "-1"}, "--ir-distance needs a distance in metres > 0, not '-1'"},
      {{"--sensor-id", "5"}, "servo id 5 is also the sensor's id"},
      {{"--fast"}, "unknown option '--fast'"},
  };
  for (const auto& [args, message] : cases) {
    Child c = startBusim(args);
    int status = 0;
    ::waitpid(c.pid, &status, 0);
    const std::string err = readFor(c.err, 500, false);
    ::close(c.out);
    ::close(c.err);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << args[0];
    EXPECT_TRUE(contains(err, "skygraph-busim: " + message)) << err;
    EXPECT_TRUE(contains(err, "usage: skygraph-busim")) << err;
  }
}

}  // namespace
}  // namespace skygraph
