// The real skygraph-run binary, as a user runs it.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tests/support/cli.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

using test::runCli;

const std::string kChain = (test::sourceDir() / "graphs/tutorial/chain_walk.json").string();

TEST(Cli, NodesJsonListsEveryRegisteredType) {
  auto r = runCli({"nodes", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_EQ(j["nodes"].size(), test::registry().all().size());
  for (const NodeType& t : test::registry().all()) {
    bool found = false;
    for (const auto& n : j["nodes"]) {
      if (n["type"] != t.info.name) continue;
      found = true;
      EXPECT_EQ(n["ports"].size(), t.ports.size()) << t.info.name;
      EXPECT_EQ(n["params"].size(), t.params.size()) << t.info.name;
    }
    EXPECT_TRUE(found) << t.info.name;
  }
  std::set<std::string> types;
  for (const auto& t : j["types"]) types.insert(t["name"]);
  for (const char* t : {"real", "int", "vector", "action", "trigger", "step_info"})
    EXPECT_TRUE(types.count(t)) << t;
}

TEST(Cli, NodesTextNamesTypesPortsAndParams) {
  auto r = runCli({"nodes"});
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("TabularQ  [rl]"), std::string::npos);
  EXPECT_NE(r.out.find("param alpha : real = 0.1, in [0, 1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in state : int"), std::string::npos);
}

TEST(Cli, ValidateRunResumeOnTheShippedGraph) {
  const fs::path dir = test::freshDir("cli-run");
  auto v = runCli({"validate", kChain});
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.out.find(": ok (3 modules, 9 links)"), std::string::npos) << v.out;
  const fs::path run = dir / "run";
  auto r = runCli({"run", kChain, "--episodes", "30", "--seed", "4", "--set", "epsilon=0.3",
                   "--out", run.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  // Piped: no progress line, only the closing one.
  EXPECT_EQ(r.out.find('\r'), std::string::npos);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("done: 30 episodes"), std::string::npos);
  auto res = runCli({"resume", run.string(), "--episodes", "50"});
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_EQ(episodeReturns(run).size(), 50u);
  // The resumed run is the uninterrupted one, every column but wall_time.
  const fs::path whole = dir / "whole";
  auto w = runCli({"run", kChain, "--episodes", "50", "--seed", "4", "--set", "epsilon=0.3",
                   "--out", whole.string()});
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_EQ(test::csvWithoutWallTime(run), test::csvWithoutWallTime(whole));
}

TEST(Cli, SigintWritesACheckpointAndExits130) {
  const fs::path dir = test::freshDir("cli-sigint");
  const fs::path run = dir / "run";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(SKYGRAPH_RUN_BINARY, "skygraph-run", "run", kChain.c_str(), "--episodes", "100000000",
          "--out", run.c_str(), static_cast<char*>(nullptr));
    _exit(99);
  }
  // Wait until episodes are being written, then interrupt as Ctrl-C would.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(run / "episodes.csv") || fs::file_size(run / "episodes.csv") < 1000) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(test::interruptAndWait(pid), 130);
  const long rows = static_cast<long>(episodeReturns(run).size());
  EXPECT_TRUE(fs::exists(run / "checkpoints" /
                         ("episode-" + std::string(8 - std::to_string(rows).size(), '0') +
                          std::to_string(rows) + ".json")))
      << rows << " rows";
  // Resuming continues where it stopped.
  auto res = runCli({"resume", run.string(), "--episodes", std::to_string(rows + 10)});
  EXPECT_EQ(res.code, 0) << res.err;
  EXPECT_EQ(static_cast<long>(episodeReturns(run).size()), rows + 10);
  const fs::path whole = dir / "whole";
  auto w = runCli({"run", kChain, "--episodes", std::to_string(rows + 10), "--out", whole.string()});
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_EQ(test::csvWithoutWallTime(run), test::csvWithoutWallTime(whole));
}

TEST(Cli, TwoRunsStartedAtOnceOnTheSameOutOneIsRefused) {
  const fs::path dir = test::freshDir("cli-two-runs");
  const fs::path run = dir / "run";
  auto start = [&](const char* err_name) {
    const pid_t pid = fork();
    if (pid == 0) {
      const int devnull = ::open("/dev/null", O_WRONLY);
      const int err = ::open((dir / err_name).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(devnull, 1);
      dup2(err, 2);
      execl(SKYGRAPH_RUN_BINARY, "skygraph-run", "run", kChain.c_str(), "--episodes", "3000",
            "--out", run.c_str(), static_cast<char*>(nullptr));
      _exit(99);
    }
    return pid;
  };
  const pid_t a = start("err-a"), b = start("err-b");
  ASSERT_GT(a, 0);
  ASSERT_GT(b, 0);
  int sa = 0, sb = 0;
  waitpid(a, &sa, 0);
  waitpid(b, &sb, 0);
  ASSERT_TRUE(WIFEXITED(sa) && WIFEXITED(sb));
  const int ca = WEXITSTATUS(sa), cb = WEXITSTATUS(sb);
  // One ran to the end; the other was refused, whichever came second.
  EXPECT_EQ(std::min(ca, cb), 0);
  EXPECT_EQ(std::max(ca, cb), 2);
  const std::string refused = test::readText(dir / (ca == 2 ? "err-a" : "err-b"));
  EXPECT_TRUE(refused.find("another skygraph-run is using") != std::string::npos ||
              refused.find("already holds a run") != std::string::npos)
      << refused;
  // Its rows are those of one run alone.
  EXPECT_EQ(episodeReturns(run).size(), 3000u);
}

TEST(Cli, HelpAndVersion) {
  auto h = runCli({"--help"});
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("usage:"), std::string::npos);
  auto v = runCli({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out, "skygraph-run 0.1.0\n");
}

}  // namespace
}  // namespace skygraph
