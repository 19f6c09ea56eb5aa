// Torque is off after the driver is destroyed, when the bus stops answering, and after the
// driver's process dies by SIGTERM, SIGINT (through the run's own handler), SIGABRT or SIGSEGV;
// the simulator records every torque-enable write.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "drivers/dynamixel/bus.h"
#include "tests/drivers/sim_fixture.h"

namespace skygraph::dynamixel {
namespace {

using test::contains;
using test::fastBus;
using test::RunningSim;

// Waits up to `ms` for every servo 1..18 to have its torque `on`.
bool allTorque(const busim::BusSimulator& sim, bool on, int ms) {
  test::Stopwatch clock;
  for (;;) {
    bool all = true;
    for (int id = 1; id <= 18; ++id) all = all && sim.torqueOn(id) == on;
    if (all) return true;
    if (clock.ms() > ms) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void torqueOnAll(Bus& bus) {
  for (int id = 1; id <= 18; ++id) bus.setTorque(static_cast<std::uint8_t>(id), true);
}

TEST(BusSafety, TorqueIsOffAfterTheBusIsDestroyed) {
  RunningSim s;
  {
    Bus bus(s.path(), 1000000, fastBus());
    torqueOnAll(bus);
    ASSERT_TRUE(allTorque(s.sim, true, 500));
  }
  EXPECT_TRUE(allTorque(s.sim, false, 500));
  // The last write of each servo is the broadcast torque off.
  const auto writes = s.sim.torqueWrites();
  ASSERT_EQ(writes.size(), 36u);
  for (std::size_t i = 18; i < 36; ++i) EXPECT_FALSE(writes[i].on);
}

TEST(BusSafety, TorqueGoesOffWhenTheBusStopsAnswering) {
  RunningSim s;
  Bus bus(s.path(), 1000000, fastBus());
  torqueOnAll(bus);
  s.sim.setMuted(true);
  test::Stopwatch clock;
  for (int i = 0; i < 2; ++i) EXPECT_THROW(bus.readWord(1, ax12::kPresentPosition), BusError);
  EXPECT_FALSE(bus.stopped());
  try {
    bus.readWord(1, ax12::kPresentPosition);
    FAIL() << "no error";
  } catch (const BusError& e) {
    EXPECT_EQ(e.kind(), BusError::Kind::kNoAnswer);
    EXPECT_TRUE(contains(e.what(), "no answer from servo 1"));
    EXPECT_TRUE(contains(e.what(),
                         "the bus stopped answering (3 requests in a row failed): "
                         "torque off was sent to all servos"))
        << e.what();
  }
  EXPECT_LT(clock.ms(), 900);
  EXPECT_TRUE(bus.stopped());
  EXPECT_TRUE(allTorque(s.sim, false, 500));
  try {
    bus.readWord(2, ax12::kPresentPosition);
    FAIL() << "no error";
  } catch (const BusError& e) {
    EXPECT_EQ(e.kind(), BusError::Kind::kStopped);
  }
}

TEST(BusSafety, TheMuteAfterOptionStopsTheBusToo) {
  busim::SimOptions o;
  o.faults.mute_after = 18;  // the 18 torque writes are answered, nothing after them
  RunningSim s(o);
  Bus bus(s.path(), 1000000, test::patientBus());
  torqueOnAll(bus);
  for (int i = 0; i < 3; ++i) EXPECT_THROW(bus.readWord(1, ax12::kPresentPosition), BusError);
  EXPECT_TRUE(bus.stopped());
  EXPECT_TRUE(allTorque(s.sim, false, 500));
}

void onChildInterrupt(int) {
  _exit(130);
}

enum class Death { kTerm, kInterruptThroughHandler, kAbort, kSegfault };

// A child process holds the bus with torque on until it dies as `how` says; returns its status.
int holdTorqueAndDie(RunningSim& s, Death how) {
  int ready[2];
  if (::pipe(ready) != 0) return -1;
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(ready[0]);
    rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    // As skygraph-run does before a run: its own Ctrl-C handler, installed first.
    if (how == Death::kInterruptThroughHandler) ::signal(SIGINT, onChildInterrupt);
    try {
      Bus bus(s.path(), 1000000, fastBus());
      torqueOnAll(bus);
      [[maybe_unused]] ssize_t n = ::write(ready[1], "R", 1);
      if (how == Death::kAbort) std::abort();
      if (how == Death::kSegfault) {
        volatile int* nowhere = nullptr;
        *nowhere = 1;
      }
      for (;;) ::pause();
    } catch (...) {
      _exit(99);
    }
  }
  ::close(ready[1]);
  pollfd p{ready[0], POLLIN, 0};
  char c = 0;
  const bool got = ::poll(&p, 1, 3000) == 1 && ::read(ready[0], &c, 1) == 1;
  ::close(ready[0]);
  EXPECT_TRUE(got) << "the child did not get the bus";
  if (got && (how == Death::kTerm || how == Death::kInterruptThroughHandler)) {
    EXPECT_TRUE(allTorque(s.sim, true, 500));
    ::kill(child, how == Death::kTerm ? SIGTERM : SIGINT);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return status;
}

TEST(BusSafety, TorqueIsOffAfterSigterm) {
  RunningSim s;
  const int status = holdTorqueAndDie(s, Death::kTerm);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_TRUE(allTorque(s.sim, false, 500));
}

TEST(BusSafety, TorqueIsOffAfterCtrlCAndTheRunsHandlerStillRuns) {
  RunningSim s;
  const int status = holdTorqueAndDie(s, Death::kInterruptThroughHandler);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << status;
  EXPECT_TRUE(allTorque(s.sim, false, 500));
}

TEST(BusSafety, TorqueIsOffAfterAbort) {
  RunningSim s;
  const int status = holdTorqueAndDie(s, Death::kAbort);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT) << status;
  EXPECT_TRUE(allTorque(s.sim, false, 500));
}

TEST(BusSafety, TorqueIsOffAfterASegfault) {
  RunningSim s;
  const int status = holdTorqueAndDie(s, Death::kSegfault);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGSEGV) << status;
  EXPECT_TRUE(allTorque(s.sim, false, 500));
}

}  // namespace
}  // namespace skygraph::dynamixel
