// Write errors while a run goes: a full disk, `ulimit -f`, a failing fsync or rename. Each stops
// the run with exit 3 and the file's name; episodes.csv keeps whole rows only; a resume once
// there is room gives the numbers of a run that never failed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/run/atomic_file.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

const fs::path kChain = test::sourceDir() / "graphs/tutorial/chain_walk.json";

RunOptions chainRun(const fs::path& out, long episodes) {
  RunOptions o;
  o.graph_file = kChain;
  o.out_dir = out;
  o.episodes = episodes;
  o.seed = 3;
  o.checkpoint_every = 50;
  return o;
}

// Faults for the length of one scope, so that a failing test leaves none for the next.
struct FaultScope {
  explicit FaultScope(const WriteFaults& f) { setWriteFaults(f); }
  ~FaultScope() { setWriteFaults({}); }
};

// Every line of episodes.csv whole: the header, then rows of six fields.
void expectWholeRows(const fs::path& run) {
  const std::string csv = test::readText(run / "episodes.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "episode,return,steps,actions,sim_time,wall_time");
  long n = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 5) << line;
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(n)) << line;
    ++n;
  }
  const std::string events = test::readText(run / "events.jsonl");
  if (!events.empty()) {
    EXPECT_EQ(events.back(), '\n');
  }
}

TEST(WriteErrors, ADiskThatFillsAtAnyByteStopsWithCode3AndResumeCompletesTheRun) {
  const fs::path whole = test::freshDir("we-whole");
  ASSERT_EQ(test::runGraph(chainRun(whole, 300)).code, kExitOk);
  // The run writes about 21 KB in all: budgets that run out in graph.json, run.json, rows,
  // events and checkpoints, every 1401 bytes.
  for (long long budget = 100; budget < 21000; budget += 1401) {
    const fs::path dir = test::freshDir("we-budget-" + std::to_string(budget));
    test::RunOutput r;
    {
      FaultScope faults({.bytes_left = budget});
      r = test::runGraph(chainRun(dir, 300));
    }
    ASSERT_EQ(r.code, kExitRunFailed) << "budget " << budget << "\n" << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(dir.string() + "/"), std::string::npos) << "names the file: " << r.err;
    if (!fs::exists(dir / "checkpoints/episode-00000000.json")) continue;  // failed in setup
    expectWholeRows(dir);
    auto res = test::resume(dir, 300);
    ASSERT_EQ(res.code, kExitOk) << "budget " << budget << "\n" << res.err;
    EXPECT_EQ(test::csvWithoutWallTime(dir), test::csvWithoutWallTime(whole))
        << "budget " << budget;
  }
}

TEST(WriteErrors, FailingFsyncOrRenameStopsWithCode3) {
  for (WriteFaults f : {WriteFaults{.fail_fsync = true}, WriteFaults{.fail_rename = true}}) {
    const fs::path dir = test::freshDir("we-sync");
    test::RunOutput r;
    {
      FaultScope faults(f);
      r = test::runGraph(chainRun(dir, 20));
    }
    EXPECT_EQ(r.code, kExitRunFailed) << r.err;
    EXPECT_NE(r.err.find(f.fail_fsync ? "cannot flush" : "cannot rename"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("Input/output error"), std::string::npos) << r.err;
  }
}

TEST(WriteErrors, UlimitFileSizeStopsTheCliWithCode3AndWholeRows) {
  const fs::path dir = test::freshDir("we-ulimit");
  const fs::path run = dir / "run";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const rlimit limit{20000, 20000};
    setrlimit(RLIMIT_FSIZE, &limit);
    signal(SIGXFSZ, SIG_IGN);
    const int err = ::open((dir / "err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(err, 2);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    execl(SKYGRAPH_RUN_BINARY, "skygraph-run", "run", kChain.c_str(), "--episodes", "2000",
          "--seed", "3", "--out", run.c_str(), static_cast<char*>(nullptr));
    _exit(99);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const std::string err = test::readText(dir / "err");
  EXPECT_NE(err.find("cannot write " + (run / "episodes.csv").string() + ": File too large"),
            std::string::npos)
      << err;
  expectWholeRows(run);
  EXPECT_LE(fs::file_size(run / "episodes.csv"), 20000u);
  // With the limit gone, resume completes what an uninterrupted run does.
  const fs::path whole = dir / "whole";
  RunOptions o = chainRun(whole, 2000);
  o.checkpoint_every = 0;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  auto res = test::resume(run, 2000);
  ASSERT_EQ(res.code, kExitOk) << res.err;
  EXPECT_EQ(test::csvWithoutWallTime(run), test::csvWithoutWallTime(whole));
}

TEST(WriteErrors, AFullTmpfsStopsWithCode3AndWholeRows) {
  const fs::path mnt = test::freshDir("we-tmpfs");
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (" << std::strerror(errno)
                 << "); the full-disk case is covered by the write-fault and ulimit tests";
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount(p.c_str()); }
  } unmount{mnt};
  auto r = test::runGraph(chainRun(mnt / "run", 100000));
  EXPECT_EQ(r.code, kExitRunFailed) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  expectWholeRows(mnt / "run");
}

}  // namespace
}  // namespace skygraph
