// Runs as a user makes them: determinism, checkpoint and resume, interrupts, failures.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/core/graph.h"
#include "engine/run/atomic_file.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

using test::chainRun;
using test::kChain;

TEST(Runner, WritesTheRunDirectory) {
  const fs::path dir = test::freshDir("runner-dir");
  RunOptions o = chainRun(dir, 20);
  o.sets = {{"epsilon", "0.2"}};
  o.arguments = {"run", "chain_walk.json", "--set", "epsilon=0.2"};
  auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  for (const char* f : {"graph.json", "run.json", "episodes.csv", "events.jsonl"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_TRUE(fs::exists(dir / "checkpoints/episode-00000020.json"));
  const Json graph = Json::parse(test::readText(dir / "graph.json"));
  EXPECT_EQ(graph["params"]["epsilon"]["value"], Json(0.2));
  const Json run = Json::parse(test::readText(dir / "run.json"));
  EXPECT_EQ(run["seed"], 1);
  EXPECT_EQ(run["episodes"], 20);
  EXPECT_EQ(run["arguments"][3], "epsilon=0.2");
  EXPECT_FALSE(run["host"].get<std::string>().empty());
  const std::string csv = test::readText(dir / "episodes.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "episode,return,steps,actions,sim_time,wall_time");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
}

TEST(Runner, SameSeedSameNumbersOtherSeedOtherNumbers) {
  const fs::path a = test::freshDir("runner-seed-a"), b = test::freshDir("runner-seed-b"),
                 c = test::freshDir("runner-seed-c");
  ASSERT_EQ(test::runGraph(chainRun(a, 50, 3)).code, kExitOk);
  ASSERT_EQ(test::runGraph(chainRun(b, 50, 3)).code, kExitOk);
  ASSERT_EQ(test::runGraph(chainRun(c, 50, 4)).code, kExitOk);
  EXPECT_EQ(test::csvWithoutWallTime(a), test::csvWithoutWallTime(b));
  EXPECT_NE(test::csvWithoutWallTime(a), test::csvWithoutWallTime(c));
}

TEST(Runner, ResumeFromAnyCheckpointEqualsTheUninterruptedRun) {
  const fs::path whole = test::freshDir("runner-whole");
  ASSERT_EQ(test::runGraph(chainRun(whole, 120, 5)).code, kExitOk);
  for (long k : {1L, 37L, 119L}) {
    const fs::path part = test::freshDir("runner-part-" + std::to_string(k));
    ASSERT_EQ(test::runGraph(chainRun(part, k, 5)).code, kExitOk);
    auto r = test::resume(part, 120);
    ASSERT_EQ(r.code, kExitOk) << r.err;
    EXPECT_EQ(test::csvWithoutWallTime(whole), test::csvWithoutWallTime(part)) << "k = " << k;
  }
}

TEST(Runner, ResumeDropsEpisodesWrittenAfterTheLastCheckpoint) {
  // A run killed between checkpoints: its csv has rows the checkpoint does not know.
  const fs::path whole = test::freshDir("runner-kill-whole");
  ASSERT_EQ(test::runGraph(chainRun(whole, 60, 2)).code, kExitOk);
  const fs::path part = test::freshDir("runner-kill-part");
  RunOptions o = chainRun(part, 60, 2);
  o.checkpoint_every = 25;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  // Keep the checkpoint of episode 50 only, as if the process died at episode 60.
  fs::remove(part / "checkpoints/episode-00000060.json");
  auto r = test::resume(part, 60);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(test::csvWithoutWallTime(whole), test::csvWithoutWallTime(part));
}

TEST(Runner, KeepsOnlyTheNewestCheckpoints) {
  const fs::path dir = test::freshDir("runner-keep");
  RunOptions o = chainRun(dir, 100);
  o.checkpoint_every = 10;
  o.keep_checkpoints = 2;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"episode-00000090.json", "episode-00000100.json"}));
}

TEST(Runner, InterruptWritesACheckpointAndExits130ThenResumes) {
  const fs::path whole = test::freshDir("runner-int-whole");
  ASSERT_EQ(test::runGraph(chainRun(whole, 30, 8)).code, kExitOk);
  const fs::path dir = test::freshDir("runner-int");
  requestInterrupt();  // arrives before the first episode: the run stops at once
  auto r = test::runGraph(chainRun(dir, 30, 8));
  clearInterrupt();
  EXPECT_EQ(r.code, kExitInterrupted);
  EXPECT_NE(r.err.find("skygraph-run resume"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "checkpoints/episode-00000000.json"));
  auto r2 = test::resume(dir, std::nullopt);  // the original target, 30
  ASSERT_EQ(r2.code, kExitOk) << r2.err;
  EXPECT_EQ(test::csvWithoutWallTime(whole), test::csvWithoutWallTime(dir));
}

TEST(Runner, ResumeExtendsAFinishedRun) {
  const fs::path whole = test::freshDir("runner-ext-whole"), dir = test::freshDir("runner-ext");
  ASSERT_EQ(test::runGraph(chainRun(whole, 40)).code, kExitOk);
  ASSERT_EQ(test::runGraph(chainRun(dir, 25)).code, kExitOk);
  ASSERT_EQ(test::resume(dir, 40).code, kExitOk);
  EXPECT_EQ(test::csvWithoutWallTime(whole), test::csvWithoutWallTime(dir));
  auto again = test::resume(dir, 40);
  EXPECT_EQ(again.code, kExitOk);
  EXPECT_NE(again.out.find("nothing to do"), std::string::npos);
}

TEST(Runner, RefusesToOverwriteARun) {
  const fs::path dir = test::freshDir("runner-twice");
  ASSERT_EQ(test::runGraph(chainRun(dir, 5)).code, kExitOk);
  auto r = test::runGraph(chainRun(dir, 5));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("already holds a run"), std::string::npos);
}

TEST(Runner, ResumeOfSomethingThatIsNotARunIsBadInput) {
  const fs::path dir = test::freshDir("runner-notarun");
  auto r = test::resume(dir, std::nullopt);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("is not a run directory"), std::string::npos);
}

TEST(Runner, UnreadableNewestCheckpointFallsBackToTheOneBefore) {
  const fs::path whole = test::freshDir("runner-torn-whole"), dir = test::freshDir("runner-torn");
  ASSERT_EQ(test::runGraph(chainRun(whole, 40)).code, kExitOk);
  RunOptions o = chainRun(dir, 40);
  o.checkpoint_every = 20;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  ASSERT_EQ(writeFileAtomically(dir / "checkpoints/episode-00000040.json", "{\"trunc"), "");
  auto r = test::resume(dir, 40);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.err.find("skipping unreadable checkpoint"), std::string::npos);
  EXPECT_EQ(test::csvWithoutWallTime(whole), test::csvWithoutWallTime(dir));
}

// A module whose reward turns into NaN at a chosen episode, as a diverging learner's would.
class NanReward final : public Module {
 public:
  static NodeInfo info() { return {"TestNanReward", "test", "Sends NaN from episode 3 on."}; }
  Slot<StepInfo> step{this, "step", handler<&NanReward::onStep>, "."};
  Signal<double> reward{this, "reward", "."};

 private:
  void onStep(const StepInfo& s) {
    reward.emit(s.episode >= 3 ? std::numeric_limits<double>::quiet_NaN() : 1.0);
  }
};

TEST(Runner, NonFiniteReturnStopsTheRunWithCode3AndNeverReachesTheCsv) {
  NodeRegistry reg;
  registerAllNodes(reg);
  reg.add<NanReward>();
  const fs::path dir = test::freshDir("runner-nan");
  const fs::path file = dir / "nan.json";
  std::ofstream(file) << R"({"skygraph": 1, "nodes": [
      {"id": "loop", "type": "EpisodeLoop", "params": {"max_steps": 4}},
      {"id": "bad", "type": "TestNanReward"}],
    "links": [{"from": "loop.control_step", "to": "bad.step"},
              {"from": "bad.reward", "to": "loop.reward"}]})";
  RunOptions o;
  o.graph_file = file;
  o.out_dir = dir / "run";
  o.episodes = 10;
  std::ostringstream out, err;
  EXPECT_EQ(startRun(o, reg, out, err), kExitRunFailed);
  EXPECT_NE(err.str().find("error: episode 3: module 'loop': the return is nan"), std::string::npos)
      << err.str();
  const std::string csv = test::readText(o.out_dir / "episodes.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header + episodes 0..2
  EXPECT_TRUE(fs::exists(o.out_dir / "checkpoints/failed-episode-3.json"));
  EXPECT_NE(test::readText(o.out_dir / "events.jsonl").find("\"type\":\"failure\""),
            std::string::npos);
}

TEST(AtomicFile, ReplacesWholeAndLeavesNoTemporary) {
  const fs::path dir = test::freshDir("atomic");
  ASSERT_EQ(writeFileAtomically(dir / "f.json", "one"), "");
  ASSERT_EQ(writeFileAtomically(dir / "f.json", "two"), "");
  EXPECT_EQ(test::readText(dir / "f.json"), "two");
  EXPECT_FALSE(fs::exists(dir / "f.json.tmp"));
  EXPECT_NE(writeFileAtomically(dir / "missing/f.json", "x"), "");
}

}  // namespace
}  // namespace skygraph
