// Checkpoints that were damaged or edited, and interrupts that cut an episode short.
#include "engine/run/checkpoint.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>

#include "engine/core/graph.h"
#include "engine/run/atomic_file.h"
#include "engine/run/episode_loop.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

const fs::path kChain = test::sourceDir() / "graphs/tutorial/chain_walk.json";

RunOptions chainRun(const fs::path& out, long episodes, long every = 0) {
  RunOptions o;
  o.graph_file = kChain;
  o.out_dir = out;
  o.episodes = episodes;
  o.seed = 6;
  o.checkpoint_every = every;
  return o;
}

std::string ck(long episode) {
  const std::string n = std::to_string(episode);
  return "checkpoints/episode-" + std::string(8 - n.size(), '0') + n + ".json";
}

TEST(Checkpoint, SealedTextOpensAndEveryChangedByteIsFound) {
  const fs::path dir = test::freshDir("ck-seal");
  ASSERT_EQ(test::runGraph(chainRun(dir, 10)).code, kExitOk);
  const std::string text = test::readText(dir / ck(10));
  Json j;
  ASSERT_EQ(openCheckpoint(text, j), "");
  // A flipped bit in a digit keeps the JSON valid but changes the numbers.
  size_t flips = 0;
  for (size_t i = 0; i < text.size(); i += 7) {
    if (text[i] < '0' || text[i] > '8') continue;
    std::string bad = text;
    bad[i] ^= 1;
    Json b;
    EXPECT_NE(openCheckpoint(bad, b), "") << "byte " << i;
    ++flips;
  }
  EXPECT_GT(flips, 20u);
}

TEST(Checkpoint, AFlippedBitFallsBackToThePreviousCheckpointWithAWarningEvent) {
  const fs::path whole = test::freshDir("ck-flip-whole"), dir = test::freshDir("ck-flip");
  ASSERT_EQ(test::runGraph(chainRun(whole, 60)).code, kExitOk);
  ASSERT_EQ(test::runGraph(chainRun(dir, 40, 20)).code, kExitOk);
  std::string text = test::readText(dir / ck(40));
  // A value of the Q table, still valid JSON.
  const size_t at = text.find("\"q\"");
  ASSERT_NE(at, std::string::npos);
  const size_t digit = text.find_first_of("123456789", at);
  text[digit] ^= 1;
  ASSERT_EQ(writeFileAtomically(dir / ck(40), text), "");
  auto r = test::resume(dir, 60);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.err.find("its checksum does not match its content"), std::string::npos) << r.err;
  EXPECT_NE(test::readText(dir / "events.jsonl").find("\"type\":\"warning\""), std::string::npos);
  EXPECT_EQ(test::csvWithoutWallTime(whole), test::csvWithoutWallTime(dir));
}

TEST(Checkpoint, NoGoodCheckpointIsBadInput) {
  const fs::path dir = test::freshDir("ck-none-good");
  RunOptions o = chainRun(dir, 10);
  o.keep_checkpoints = 1;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  std::string text = test::readText(dir / ck(10));
  text[text.find("\"seed\":") + 7] ^= 1;
  ASSERT_EQ(writeFileAtomically(dir / ck(10), text), "");
  auto r = test::resume(dir, 20);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("has no good checkpoint to resume from"), std::string::npos) << r.err;
}

TEST(Checkpoint, EveryFieldIsCheckedEvenUnderAGoodChecksum) {
  const fs::path dir = test::freshDir("ck-fields");
  RunOptions o = chainRun(dir, 10);
  o.keep_checkpoints = 1;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  const Json good = Json::parse(test::readText(dir / ck(10)));
  const auto csv_size = fs::file_size(dir / "episodes.csv");
  struct Case {
    const char* field;
    Json value;  // null: the field is removed
    const char* message;
  } cases[] = {
      {"csv_bytes", nullptr, "\"csv_bytes\" is missing"},
      {"csv_bytes", "12", "\"csv_bytes\" is not a whole number of bytes"},
      {"csv_bytes", -5, "\"csv_bytes\" is not a whole number of bytes"},
      {"csv_bytes", csv_size + 1, "bytes of episodes.csv, which has"},
      {"events_bytes", 1.5, "\"events_bytes\" is not"},
      {"episodes_done", "3", "\"episodes_done\" is not"},
      {"seed", -1, "\"seed\" is not"},
      {"wall_time", "x", "\"wall_time\" is not"},
      {"structure", Json::array(), "\"structure\" is not"},
      {"modules", nullptr, "\"modules\" is missing"},
      {"skygraph_checkpoint", 2, "\"skygraph_checkpoint\" is not"},
  };
  for (const Case& c : cases) {
    Json bad = good;
    if (c.value.is_null())
      bad.erase(c.field);
    else
      bad[c.field] = c.value;
    ASSERT_EQ(writeFileAtomically(dir / ck(10), sealCheckpoint(bad)), "");
    auto r = test::resume(dir, 20);
    EXPECT_EQ(r.code, kExitBadInput) << c.field << " " << c.value;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(fs::file_size(dir / "episodes.csv"), csv_size);
  }
}

// Sends two interrupts (a user's second Ctrl-C) at one step of one episode, when armed.
// Episodes 15 to 17 take a while, as episodes long enough for a person to press Ctrl-C twice do.
std::atomic<long> g_cut_episode{-1};
class CutShort final : public Module {
 public:
  static NodeInfo info() { return {"TestCutShort", "test", "Interrupts twice mid-episode."}; }
  Slot<StepInfo> step{this, "step", handler<&CutShort::onStep>, "."};

 private:
  void onStep(const StepInfo& s) {
    if (s.episode >= 15 && s.episode <= 17)
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    if (s.episode == g_cut_episode.load() && s.step == 3) {
      g_cut_episode.store(-1);
      requestInterrupt();
      requestInterrupt();
    }
  }
};

TEST(Checkpoint, AnEpisodeCutShortIsNotLearnedFromNorCountedAndRunsAgainOnResume) {
  NodeRegistry reg;
  registerAllNodes(reg);
  reg.add<CutShort>();
  Json g = Json::parse(test::readText(kChain));
  g["nodes"].push_back({{"id", "cut"}, {"type", "TestCutShort"}});
  g["links"].push_back({{"from", "loop.control_step"}, {"to", "cut.step"}});
  const fs::path dir = test::freshDir("ck-cut");
  std::ofstream(dir / "cut.json") << g.dump();
  auto run = [&](const fs::path& out, long cut_at, std::string& err) {
    RunOptions o = chainRun(out, 40);
    o.graph_file = dir / "cut.json";
    g_cut_episode.store(cut_at);
    std::ostringstream os, es;
    const int code = startRun(o, reg, os, es);
    clearInterrupt();
    err = es.str();
    return code;
  };
  std::string err;
  ASSERT_EQ(run(dir / "whole", -1, err), kExitOk) << err;
  ASSERT_EQ(run(dir / "part", 17, err), kExitInterrupted) << err;
  EXPECT_NE(err.find("interrupted after episode 17 of 40 (the episode in progress was cut short"),
            std::string::npos)
      << err;
  EXPECT_EQ(episodeReturns(dir / "part").size(), 17u);
  EXPECT_TRUE(fs::exists(dir / "part" / ck(17)));
  std::ostringstream os, es;
  ASSERT_EQ(resumeRun(dir / "part", std::nullopt, false, reg, os, es), kExitOk) << es.str();
  EXPECT_EQ(test::csvWithoutWallTime(dir / "whole"), test::csvWithoutWallTime(dir / "part"));

  // A short episode cut (the state before it may not have been kept): resume may go back
  // further, but never starts from a state that learned from the cut episode.
  ASSERT_EQ(run(dir / "short", 5, err), kExitInterrupted) << err;
  EXPECT_TRUE(err.find("(the episode in progress was cut short and will run again)") !=
                  std::string::npos ||
              err.find("(the episode in progress was cut short); resume continues from the "
                       "checkpoint of episode 0") != std::string::npos)
      << err;
  std::ostringstream os2, es2;
  ASSERT_EQ(resumeRun(dir / "short", std::nullopt, false, reg, os2, es2), kExitOk) << es2.str();
  EXPECT_EQ(test::csvWithoutWallTime(dir / "whole"), test::csvWithoutWallTime(dir / "short"));
}

}  // namespace
}  // namespace skygraph
