// A run killed (SIGKILL: no handler runs) at every phase of writing a checkpoint or its setup
// files: a resume, or a new start in the same folder, gives the numbers of a run never killed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include "engine/run/atomic_file.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

const char* const kPhases[] = {"before_temp", "mid_write", "before_fsync", "before_rename",
                               "after_rename"};

RunOptions chainRun(const fs::path& out) {
  RunOptions o;
  o.graph_file = test::sourceDir() / "graphs/tutorial/chain_walk.json";
  o.out_dir = out;
  o.episodes = 40;
  o.seed = 9;
  o.checkpoint_every = 10;
  return o;
}

// Set in the child before the run; the hook kills it where they say.
const char* g_kill_phase = "";
const char* g_kill_file = "";

void killAt(const char* phase, const std::string& label) {
  if (std::strcmp(phase, g_kill_phase) == 0 && label.find(g_kill_file) != std::string::npos)
    ::raise(SIGKILL);
}

// Runs chainRun(out) in a child process killed at `phase` of writing `file`.
void runKilledAt(const fs::path& out, const char* phase, const char* file) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    g_kill_phase = phase;
    g_kill_file = file;
    setWriteFaults({.at_phase = killAt});
    test::runGraph(chainRun(out));
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << phase << " " << file << ": the run was not killed";
}

TEST(Crash, KilledAtEveryPhaseOfACheckpointResumesToTheUninterruptedRun) {
  const fs::path whole = test::freshDir("crash-whole");
  ASSERT_EQ(test::runGraph(chainRun(whole)).code, kExitOk);
  for (const char* phase : kPhases) {
    const fs::path dir = test::freshDir(std::string("crash-ck-") + phase);
    runKilledAt(dir, phase, "episode-00000020.json");
    auto r = test::resume(dir, 40);
    ASSERT_EQ(r.code, kExitOk) << phase << "\n" << r.err;
    EXPECT_EQ(test::csvWithoutWallTime(dir), test::csvWithoutWallTime(whole)) << phase;
  }
}

TEST(Crash, KilledWhileWritingTheSetupFilesStartsAgainInTheSameFolder) {
  const fs::path whole = test::freshDir("crash-setup-whole");
  ASSERT_EQ(test::runGraph(chainRun(whole)).code, kExitOk);
  int n = 0;
  for (const char* file : {"graph.json", "run.json", "episode-00000000.json"}) {
    for (const char* phase : kPhases) {
      // Not named after the file: the hook matches the file by its path.
      const fs::path dir = test::freshDir("crash-setup-" + std::to_string(n++));
      runKilledAt(dir, phase, file);
      const bool resumable =
          std::string(file) == "episode-00000000.json" && std::string(phase) == "after_rename";
      auto r = resumable ? test::resume(dir, 40) : test::runGraph(chainRun(dir));
      ASSERT_EQ(r.code, kExitOk) << file << " " << phase << "\n" << r.err;
      EXPECT_EQ(test::csvWithoutWallTime(dir), test::csvWithoutWallTime(whole))
          << file << " " << phase;
    }
  }
}

}  // namespace
}  // namespace skygraph
