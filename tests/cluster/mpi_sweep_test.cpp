// MPI sweeps under the real mpirun (Open MPI), three ranks on this machine: the runs equal the
// local sweep's and `skygraph-run run`'s, with and without a shared file system; a rank killed
// mid-run fails the job and the same command then completes the sweep to the same numbers;
// Ctrl-C to mpirun stops at checkpoints; a failing run is reported; one rank alone is refused.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "engine/core/json_value.h"
#include "engine/sweep/sweep_directory.h"
#include "tests/support/cli.h"
#include "tests/support/processes.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;
using test::csvWithoutWallTime;
using test::readText;
using test::runCli;

// mpirun refuses root without these; CI runs as root.
const bool kRootAllowed = [] {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  return true;
}();

fs::path writeFile(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::vector<std::string> mpirunArgs(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> all = {SKYGRAPH_MPIRUN, "-n", std::to_string(ranks), "--oversubscribe",
                                  SKYGRAPH_RUN_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

// `mpirun -n RANKS skygraph-run ARGS`, waited for.
test::CliResult mpirun(int ranks, const std::vector<std::string>& args, const fs::path& dir) {
  std::string cmd;
  for (const auto& a : mpirunArgs(ranks, args)) cmd += test::shellQuote(a) + " ";
  cmd += "</dev/null >" + test::shellQuote((dir / "mpirun.out").string()) + " 2>" +
         test::shellQuote((dir / "mpirun.err").string());
  const int status = std::system(cmd.c_str());
  test::CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(dir / "mpirun.out");
  r.err = readText(dir / "mpirun.err");
  return r;
}

// The same, started in the background: its pid; stdout and stderr go to DIR/mpirun.log.
pid_t startMpirun(int ranks, const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<std::string> all = mpirunArgs(ranks, args);
  const fs::path log = dir / "mpirun.log";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The pid of MPI rank `rank` among mpirun's children (its environment names the rank).
pid_t rankPid(pid_t mpirun, int rank) {
  for (pid_t child : test::childrenOf(mpirun)) {
    const std::string env = readText(fs::path("/proc") / std::to_string(child) / "environ");
    if (env.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
        std::string::npos)
      return child;
  }
  return -1;
}

const std::string kChain = (test::sourceDir() / "graphs/tutorial/chain_walk.json").string();

// Four chain-walk runs long enough (from two seconds each on a quiet machine: rank 0 may hold a
// run's first checkpoint only when its worker is well on) that a signal lands mid-run, with a
// checkpoint every 10000 episodes.
std::string longSweep() {
  return R"({"skygraph_sweep": 1, "name": "chain", "episodes": 200000, "checkpoint_every": 10000,
    "seeds": [1, 2, 3, 4], "conditions": [{"id": "chain", "graph": ")" + kChain + R"("}]})";
}

// The local sweep of longSweep(), once for the tests that compare with it, in a folder of the
// test's own.
const fs::path& localLongSweep() {
  static const fs::path out = [] {
    const fs::path dir = test::freshDirOfThisTest("mpi-local-long");
    const fs::path file = writeFile(dir, "chain.sweep.json", longSweep());
    auto r = runCli({"sweep", file.string(), "--jobs", "2", "--out", (dir / "out").string()});
    EXPECT_EQ(r.code, 0) << r.err;
    return dir / "out";
  }();
  return out;
}

// Until `ready` holds (polled), at most 60 s.
template <typename F>
bool waitFor(F ready) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Runs of longSweep() rank 0 holds whole, and whether one is part way (a checkpoint past 0).
struct Progress {
  int finished = 0;
  bool part_way = false;
};
Progress progress(const fs::path& out) {
  Progress p;
  for (int seed = 1; seed <= 4; ++seed) {
    const long ck = newestCheckpoint(out / "chain" / ("seed-" + std::to_string(seed)));
    if (ck == 200000) ++p.finished;
    if (ck > 0 && ck < 200000) p.part_way = true;
  }
  return p;
}

TEST(MpiSweep, RunsEqualTheLocalSweepAndSkygraphRunWithOrWithoutASharedFileSystem) {
  const fs::path dir = test::freshDir("mpi-equal");
  const std::string maze = (test::sourceDir() / "graphs/maze2d").string();
  const fs::path file = writeFile(dir, "maze.sweep.json", R"({"skygraph_sweep": 1,
    "name": "maze", "episodes": 20, "checkpoint_every": 5, "seeds": [1, 2],
    "conditions": [{"id": "dcob", "graph": ")" + maze + R"(/dcob.json"},
                   {"id": "radial", "graph": ")" + maze + R"(/radial.json", "set": {"directions": 64}}]})");
  auto local = runCli({"sweep", file.string(), "--jobs", "2", "--out", (dir / "local").string()});
  ASSERT_EQ(local.code, 0) << local.err;
  for (const std::string mode : {"private", "shared"}) {
    std::vector<std::string> args = {"sweep", file.string(), "--mpi", "--out",
                                     (dir / mode).string()};
    if (mode == "shared") args.push_back("--shared-fs");
    auto r = mpirun(3, args, dir);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("2 at a time (MPI ranks 1-2; rank 0 schedules)"), std::string::npos) << r.out;
    for (const auto& [cond, graph, set] : std::vector<std::array<std::string, 3>>{
             {"dcob", "dcob", ""}, {"radial", "radial", "directions=64"}})
      for (const char* seed : {"1", "2"}) {
        const fs::path run = dir / mode / cond / (std::string("seed-") + seed);
        const fs::path solo = dir / ("solo-" + cond + "-" + seed);
        if (!fs::exists(solo)) {
          std::vector<std::string> a = {"run", maze + "/" + graph + ".json", "--seed", seed,
                                        "--episodes", "20", "--out", solo.string()};
          if (!set.empty()) a.insert(a.end(), {"--set", set});
          ASSERT_EQ(runCli(a).code, 0);
        }
        const fs::path twin = dir / "local" / cond / (std::string("seed-") + seed);
        EXPECT_EQ(episodeReturns(run).size(), 20u) << run;
        EXPECT_EQ(csvWithoutWallTime(run), csvWithoutWallTime(twin)) << run;
        EXPECT_EQ(csvWithoutWallTime(run), csvWithoutWallTime(solo)) << run;
        // The run directory as the local sweep leaves it: the same files, the same checkpoints.
        for (const char* f : {"run.json", "graph.json", "events.jsonl",
                              "checkpoints/episode-00000010.json",
                              "checkpoints/episode-00000015.json",
                              "checkpoints/episode-00000020.json"})
          EXPECT_TRUE(fs::is_regular_file(run / f)) << run / f;
        EXPECT_FALSE(fs::exists(run / "checkpoints/episode-00000005.json"))
            << "keep_checkpoints (3) holds on rank 0 too";
        // What it ran, as the local sweep records it (but for its own --out).
        Json arguments = Json::parse(readText(twin / "run.json"))["arguments"];
        ASSERT_EQ(arguments[6], "--out");
        arguments[7] = run.string();
        EXPECT_EQ(Json::parse(readText(run / "run.json"))["arguments"], arguments);
      }
    const Json status = Json::parse(readText(dir / mode / "status.json"));
    EXPECT_EQ(status["runs_done"], 4);
    EXPECT_EQ(status["episodes_done"], 80);
    EXPECT_EQ(status["finished"], true);
  }
}

TEST(MpiSweep, AFailingRunIsReportedWithItsRankAndTheOthersRun) {
  const fs::path dir = test::freshDir("mpi-fail");
  // A walk longer than the learner's table: the run fails once the walker leaves the table.
  std::string graph = readText(kChain);
  graph.replace(graph.find("\"length\": 11"), 12, "\"length\": 40");
  const fs::path broken = writeFile(dir, "broken.json", graph);
  const fs::path file = writeFile(dir, "mixed.sweep.json", R"({"skygraph_sweep": 1,
    "name": "mixed", "episodes": 50, "seeds": [1],
    "conditions": [{"id": "broken", "graph": ")" + broken.string() + R"("},
                   {"id": "fine", "graph": ")" + kChain + R"("}]})");
  const fs::path out = dir / "out";
  auto r = mpirun(3, {"sweep", file.string(), "--mpi", "--out", out.string()}, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("run broken seed 1 failed on rank "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(exit 3: error: episode"), std::string::npos) << r.err;
  EXPECT_NE(readText(out / "broken" / "seed-1.log").find("module 'learner'"), std::string::npos);
  EXPECT_EQ(episodeReturns(out / "fine" / "seed-1").size(), 50u);
  const Json failures = Json::parse(readText(out / "failures.json"));
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0]["condition"], "broken");
}

TEST(MpiSweep, AKilledRankFailsTheJobAndTheSameCommandCompletesTheSweepToTheSameNumbers) {
  const fs::path& local = localLongSweep();
  const fs::path dir = test::freshDir("mpi-killed");
  const fs::path file = writeFile(dir, "chain.sweep.json", longSweep());
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {"sweep", file.string(), "--mpi", "--out", out.string()};
  const pid_t pid = startMpirun(3, args, dir);
  // Once two runs are whole on rank 0 and a third is part way.
  ASSERT_TRUE(waitFor([&] {
    const Progress p = progress(out);
    return p.finished >= 2 && p.part_way;
  })) << readText(dir / "mpirun.log");
  const pid_t rank1 = rankPid(pid, 1);
  ASSERT_GT(rank1, 0);
  kill(rank1, SIGKILL);
  EXPECT_NE(waitExit(pid), 0);
  const std::string log = readText(dir / "mpirun.log");
  EXPECT_NE(log.find("exited on signal 9"), std::string::npos) << log;  // mpirun's word
  EXPECT_NE(log.find("stopping (SIGINT/SIGTERM"), std::string::npos) << log;  // rank 0's
  EXPECT_NE(log.find(" was running on rank "), std::string::npos) << log;
  const Progress kept = progress(out);
  EXPECT_GE(kept.finished, 2) << "finished runs are kept";
  const std::string first = csvWithoutWallTime(out / "chain" / "seed-1");

  auto rerun = mpirun(3, args, dir);
  ASSERT_EQ(rerun.code, 0) << rerun.out << rerun.err;
  EXPECT_NE(rerun.out.find(std::to_string(kept.finished) + " done already"), std::string::npos)
      << rerun.out;
  EXPECT_EQ(csvWithoutWallTime(out / "chain" / "seed-1"), first) << "a finished run is not run again";
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / ("skygraph-sweep-" + std::string(host) + "-" +
                                                       std::to_string(rank1))))
      << "the killed worker's scratch folder is removed by the next worker on its host";
  for (int seed = 1; seed <= 4; ++seed) {
    const std::string s = "seed-" + std::to_string(seed);
    EXPECT_EQ(csvWithoutWallTime(out / "chain" / s), csvWithoutWallTime(local / "chain" / s)) << s;
  }
}

TEST(MpiSweep, CtrlCToMpirunStopsTheRunsAtCheckpointsAndTheSameCommandCompletesTheSweep) {
  const fs::path& local = localLongSweep();
  const fs::path dir = test::freshDir("mpi-interrupt");
  const fs::path file = writeFile(dir, "chain.sweep.json", longSweep());
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {"sweep", file.string(), "--mpi", "--out", out.string()};
  const pid_t pid = startMpirun(3, args, dir);
  ASSERT_TRUE(waitFor([&] { return progress(out).part_way; })) << readText(dir / "mpirun.log");
  kill(pid, SIGINT);
  EXPECT_NE(waitExit(pid), 0);
  const std::string log = readText(dir / "mpirun.log");
  EXPECT_NE(log.find("runs done; every run stopped at a checkpoint"), std::string::npos) << log;
  EXPECT_LT(progress(out).finished, 4) << "Ctrl-C stopped the sweep before its end";
  EXPECT_EQ(Json::parse(readText(out / "failures.json")), Json::array()) << "no run failed";
  auto rerun = mpirun(3, args, dir);
  ASSERT_EQ(rerun.code, 0) << rerun.out << rerun.err;
  for (int seed = 1; seed <= 4; ++seed) {
    const std::string s = "seed-" + std::to_string(seed);
    EXPECT_EQ(csvWithoutWallTime(out / "chain" / s), csvWithoutWallTime(local / "chain" / s)) << s;
  }
}

TEST(MpiSweep, OneRankAloneIsRefusedAndWritesNothing) {
  const fs::path dir = test::freshDir("mpi-one");
  const fs::path file = writeFile(dir, "chain.sweep.json", longSweep());
  auto r = mpirun(1, {"sweep", file.string(), "--mpi", "--out", (dir / "out").string()}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--mpi needs at least 2 MPI ranks"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace skygraph
