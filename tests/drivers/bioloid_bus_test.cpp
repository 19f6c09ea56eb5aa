// The Bioloid node's connection "port" against the ODE King Spider behind the pty bus
// (skygraph-busim's SpiderBackend, in lockstep, on a thread of this process): the crawling graph
// through the bus has the direct run's structure with quantised positions; bad ports, bauds and
// missing servos are refused at load naming the parameter; a servo unplugged and a checksum
// fault during a run stop it with exit 3 naming the servo; torque is off after the run ends and
// after SIGTERM; the operator's emergency key stops the run.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <thread>

#include "drivers/busim/bus_simulator.h"
#include "drivers/busim/pty.h"
#include "drivers/busim/sim_options.h"
#include "drivers/busim/spider_backend.h"
#include "drivers/dynamixel/control_table.h"
#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "engine/run/operator_controls.h"
#include "tests/drivers/sim_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/run_helpers.h"

namespace skygraph::test {
namespace {

const std::filesystem::path kCrawl = sourceDir() / "graphs/bioloid/crawl_dcob.json";

struct SpiderSim {
  explicit SpiderSim(busim::SimOptions o = {}, busim::SimClock clock = busim::SimClock::kLockstep) {
    busim::SpiderBackendOptions so;
    so.clock = clock;
    auto b = std::make_unique<busim::SpiderBackend>(so);
    backend = b.get();
    sim = std::make_unique<busim::BusSimulator>(std::move(o), std::move(b));
    sim->start();
  }
  const std::string& path() const { return sim->slavePath(); }
  // Of the servos on the bus: one unplugged cannot hear the torque off.
  bool anyTorqueOn() const {
    const auto& missing = sim->options().faults.missing;
    for (int id = 1; id <= 18; ++id)
      if (std::find(missing.begin(), missing.end(), id) == missing.end() && sim->torqueOn(id))
        return true;
    return false;
  }
  // The torque-off packet is written before the run returns, and read by the simulator's thread
  // soon after: waits up to a second for it.
  bool allTorqueOffSoon() const {
    for (int i = 0; i < 100 && anyTorqueOn(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return !anyTorqueOn();
  }
  busim::SpiderBackend* backend = nullptr;
  std::unique_ptr<busim::BusSimulator> sim;
};

RunOptions crawl(const std::filesystem::path& out, long episodes, const std::string& max_time) {
  RunOptions o;
  o.graph_file = kCrawl;
  o.out_dir = out;
  o.episodes = episodes;
  o.seed = 1;
  o.sets = {{"max_time", max_time}};
  return o;
}

RunOptions onBus(RunOptions o, const std::string& port) {
  o.sets.push_back({"connection", "port"});
  o.sets.push_back({"port", port});
  o.sets.push_back({"pace", "false"});
  // The simulator shares this busy machine's cores: a stall is not a missing servo.
  o.sets.push_back({"reply_timeout", "200"});
  return o;
}

std::vector<std::vector<std::string>> csvRows(const std::filesystem::path& dir) {
  std::istringstream in(readText(dir / "episodes.csv"));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string robotGraph(const std::string& port, int baud = 1000000) {
  return R"({"skygraph": 1, "nodes": [
    {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.1, "max_time": 0.5}},
    {"id": "robot", "type": "Bioloid", "params": {"connection": "port", "pace": false,
      "reply_timeout": 200,
      "port": ")" + port + R"(", "baud": )" + std::to_string(baud) + R"(}}],
  "links": [
    {"from": "loop.episode_start", "to": "robot.episode_start"},
    {"from": "loop.control_step", "to": "robot.control_step"},
    {"from": "robot.end", "to": "loop.end_episode"}]})";
}

std::string loadProblems(const std::string& text) {
  const LoadResult r = loadGraphText(text, "bioloid.json", ".", registry());
  return r.ok() ? "" : formatProblems(r.problems);
}

TEST(BioloidThroughTheBus, LockstepRunsHaveTheDirectRunsStructure) {
  SpiderSim s;
  const auto direct_dir = freshDirOfThisTest("direct");
  const auto bus_dir = freshDirOfThisTest("bus");
  std::filesystem::remove_all(direct_dir);
  std::filesystem::remove_all(bus_dir);
  const RunOutput direct = runGraph(crawl(direct_dir, 3, "3"));
  ASSERT_EQ(direct.code, 0) << direct.err;
  const RunOutput bus = runGraph(onBus(crawl(bus_dir, 3, "3"), s.path()));
  ASSERT_EQ(bus.code, 0) << bus.err;
  const auto a = csvRows(direct_dir), b = csvRows(bus_dir);
  ASSERT_EQ(a.size(), 4u);  // the header and 3 episodes
  ASSERT_EQ(b.size(), a.size());
  EXPECT_EQ(a[0], b[0]);
  for (std::size_t i = 1; i < a.size(); ++i) {
    EXPECT_EQ(a[i][0], b[i][0]);  // episode
    EXPECT_EQ(a[i][2], b[i][2]);  // steps: 30 cycles of 0.1 s each way
    EXPECT_EQ(a[i][4], b[i][4]);  // sim_time
    EXPECT_TRUE(std::isfinite(std::stod(b[i][1])));
  }
  // Each cycle: one SYNC_WRITE, 18 position reads and one IR read; and the start of each episode.
  EXPECT_GE(s.sim->stats().packets, 3u * 30 * 20);
  EXPECT_EQ(s.sim->stats().bad_packets, 0u);
  EXPECT_TRUE(s.allTorqueOffSoon()) << "torque left on after the run ended";
  std::filesystem::remove_all(direct_dir);
  std::filesystem::remove_all(bus_dir);
}

TEST(BioloidThroughTheBus, PositionsAreQuantisedAsTheAx12ReportsThem) {
  SpiderSim s;
  LoadResult r = loadGraphText(robotGraph(s.path()), "bioloid.json", ".", registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  r.graph->resetAll();
  const EpisodeResult e = static_cast<EpisodeLoop*>(r.graph->find("loop"))->runEpisode(0);
  EXPECT_EQ(e.steps, 5);
  const auto* q = static_cast<OutPort<Eigen::VectorXd>*>(r.graph->findPort("robot.joint_angles"));
  ASSERT_EQ(q->get().size(), 18);
  const double step = dynamixel::ax12::kDegreesPerStep * M_PI / 180;
  for (int j = 0; j < 18; ++j) {
    const double k = q->get()[j] / step;
    EXPECT_NEAR(k, std::round(k), 1e-6) << "q" << j + 1 << " = " << q->get()[j];
  }
  EXPECT_NEAR(q->get()[0], -M_PI / 9, 0.03);  // the start pose holds
  const auto* d = static_cast<OutPort<double>*>(r.graph->findPort("robot.distance"));
  EXPECT_GT(d->get(), 50.0);  // the wall 1 m ahead, through the AX-S1's coarse byte
}

TEST(BioloidThroughTheBus, TheSimulatorsSpiderOptionsAreCheckedNamingTheOption) {
  busim::ProgramOptions o;
  EXPECT_EQ(busim::parseProgramOptions({"--backend", "spider", "--clock", "lockstep",
                                        "--wall-distance", "0.6", "--stepper", "exact",
                                        "--faults-after", "300"},
                                       o),
            "");
  EXPECT_EQ(o.backend, "spider");
  EXPECT_TRUE(o.lockstep);
  EXPECT_EQ(o.wall_distance, 0.6);
  EXPECT_FALSE(o.quick_step);
  EXPECT_EQ(o.sim.faults.faults_after, 300);
  auto error = [](std::vector<std::string> args) {
    busim::ProgramOptions p;
    return busim::parseProgramOptions(args, p);
  };
  EXPECT_TRUE(contains(error({"--backend", "ode"}), "--backend needs first-order or spider"));
  EXPECT_TRUE(contains(error({"--clock", "lockstep"}), "--clock is for --backend spider"));
  EXPECT_TRUE(contains(error({"--backend", "spider", "--clock", "fast"}), "real or lockstep"));
  EXPECT_TRUE(contains(error({"--backend", "spider", "--wall-distance", "2"}), "below 1.5"));
  EXPECT_TRUE(contains(error({"--backend", "spider", "--ids", "1-19"}), "not 19"));
  EXPECT_TRUE(contains(error({"--backend", "spider", "--ir-distance", "0.3"}), "--wall-distance"));
}

TEST(BioloidThroughTheBus, TheOperatorsEndKeyEndsTheEpisode) {
  SpiderSim s;
  LoadResult r = loadGraphText(robotGraph(s.path()), "bioloid.json", ".", registry());
  ASSERT_TRUE(r.ok()) << formatProblems(r.problems);
  r.graph->resetAll();
  requestOperatorEndEpisode();  // as the "e" key does
  const EpisodeResult e = static_cast<EpisodeLoop*>(r.graph->find("loop"))->runEpisode(0);
  EXPECT_EQ(e.end_reason, "operator");
  EXPECT_EQ(e.steps, 1);
  EXPECT_FALSE(takeOperatorEndEpisode());  // taken once
  clearOperatorControls();
}

TEST(BioloidThroughTheBus, BadPortsBaudsAndMissingServosAreRefusedNamingTheParameter) {
  std::string p = loadProblems(robotGraph("/dev/no-such-port"));
  EXPECT_TRUE(contains(p, "robot") && contains(p, "'port'") && contains(p, "/dev/no-such-port"))
      << p;
  p = loadProblems(robotGraph(""));
  EXPECT_TRUE(contains(p, "'port'") && contains(p, "is empty")) << p;
  {
    busim::SimOptions o;
    o.baud = 57600;
    SpiderSim slow(o);
    p = loadProblems(robotGraph(slow.path(), 1000000));
    EXPECT_TRUE(contains(p, "robot") && contains(p, "'baud'") && contains(p, "no servo answered"))
        << p;
  }
  {
    busim::SimOptions o;
    o.faults.missing = {5, 7};
    SpiderSim gaps(o);
    p = loadProblems(robotGraph(gaps.path()));
    EXPECT_TRUE(contains(p, "'port'") && contains(p, "servos 5, 7")) << p;
  }
  {
    SpiderSim busy;
    dynamixel::Bus other(busy.path(), 1000000);
    p = loadProblems(robotGraph(busy.path()));
    EXPECT_TRUE(contains(p, "'port'") && contains(p, busy.path())) << p;
  }
}

// A fault that starts after `after` packets: during the first episode's cycles.
void expectRunStopsNaming(busim::Faults f, const std::string& servo, const std::string& what) {
  busim::SimOptions o;
  f.faults_after = 300;
  o.faults = f;
  SpiderSim s(o);
  const auto dir = freshDirOfThisTest("fault");
  std::filesystem::remove_all(dir);
  const RunOutput r = runGraph(onBus(crawl(dir, 2, "3"), s.path()));
  EXPECT_EQ(r.code, kExitRunFailed) << r.err;
  EXPECT_TRUE(contains(r.err, "module 'robot'") && contains(r.err, servo) &&
              contains(r.err, what) && contains(r.err, "torque off"))
      << r.err;
  EXPECT_TRUE(s.allTorqueOffSoon()) << "torque left on after a bus error";
  std::filesystem::remove_all(dir);
}

TEST(BioloidThroughTheBus, AServoUnpluggedDuringARunStopsItNamingTheServo) {
  busim::Faults f;
  f.missing = {5};
  expectRunStopsNaming(f, "servo 5", "no answer");
}

TEST(BioloidThroughTheBus, AChecksumFaultDuringARunStopsItNamingTheServo) {
  busim::Faults f;
  f.checksum_every = 1;
  expectRunStopsNaming(f, "servo ", "checksum");
}

// skygraph-run as a child on the simulator's pty; stdin `stdin_fd` (-1: /dev/null).
pid_t spawnRun(const std::vector<std::string>& args, const std::filesystem::path& err_file,
               int stdin_fd = -1) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = stdin_fd >= 0 ? stdin_fd : ::open("/dev/null", O_RDONLY);
    ::dup2(in, STDIN_FILENO);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(err, STDERR_FILENO);
    ::dup2(err, STDOUT_FILENO);
    if (stdin_fd >= 0) ::setsid();
    std::vector<char*> argv{const_cast<char*>(SKYGRAPH_RUN_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(SKYGRAPH_RUN_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> busRunArgs(const std::filesystem::path& dir, const std::string& port) {
  return {"run",          kCrawl.string(), "--episodes", "50",          "--out",
          dir.string(),   "--set",         "connection=port", "--set", "port=" + port,
          "--set",        "pace=false",   "--set",    "max_time=5",
          "--set",        "reply_timeout=200"};
}

// Up to 10 s for the child to load the graph and run `n` packets' worth of cycles.
bool waitForPackets(const SpiderSim& s, std::size_t n) {
  for (int i = 0; i < 1000 && s.sim->stats().packets < n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return s.sim->stats().packets >= n;
}

// A child that never got going is killed, so that no run outlives its test.
void stopChild(pid_t pid) {
  ::kill(pid, SIGKILL);
  waitExit(pid);
}

TEST(BioloidThroughTheBus, TorqueIsOffAfterSigterm) {
  SpiderSim s;
  const auto dir = freshDirOfThisTest("term");
  std::filesystem::remove_all(dir);
  const pid_t pid = spawnRun(busRunArgs(dir, s.path()), dir.string() + ".err");
  if (!waitForPackets(s, 400)) {
    stopChild(pid);
    FAIL() << "the run never got going: " << readText(dir.string() + ".err");
  }
  EXPECT_TRUE(s.anyTorqueOn());
  ::kill(pid, SIGTERM);
  const int code = waitExit(pid);
  const std::string err = readText(dir.string() + ".err");
  EXPECT_EQ(code, kExitInterrupted) << err;
  EXPECT_TRUE(s.allTorqueOffSoon()) << "torque left on after SIGTERM: " << err;
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir.string() + ".err");
}

TEST(BioloidThroughTheBus, TheEmergencyKeyTurnsTorqueOffAndStopsTheRun) {
  SpiderSim s;
  const auto dir = freshDirOfThisTest("estop");
  std::filesystem::remove_all(dir);
  busim::Pty terminal;  // the operator's terminal: the child's stdin is its slave
  const pid_t pid = spawnRun(busRunArgs(dir, s.path()), dir.string() + ".err", terminal.slave());
  if (!waitForPackets(s, 400) || !s.anyTorqueOn()) {
    stopChild(pid);
    FAIL() << "the run never got going: " << readText(dir.string() + ".err");
  }
  // The keys are read once the robot node has armed them and the terminal is in raw mode.
  for (int i = 0; i < 500 && !contains(readText(dir.string() + ".err"), "operator keys"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!contains(readText(dir.string() + ".err"), "operator keys")) {
    stopChild(pid);
    FAIL() << "the keys were never armed: " << readText(dir.string() + ".err");
  }
  ASSERT_EQ(::write(terminal.master(), "x", 1), 1);
  EXPECT_EQ(waitExit(pid), kExitInterrupted);
  const std::string err = readText(dir.string() + ".err");
  EXPECT_TRUE(contains(err, "operator keys: e ends the episode") && contains(err, "EMERGENCY STOP"))
      << err;
  EXPECT_TRUE(contains(err, "interrupted after episode")) << err;
  EXPECT_TRUE(s.allTorqueOffSoon()) << "torque left on after the emergency stop";
  EXPECT_TRUE(std::filesystem::exists(dir / "checkpoints"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove(dir.string() + ".err");
}

}  // namespace
}  // namespace skygraph::test
