// A run directory's files as MPI sweep messages: packed and unpacked whole, only what changed
// sent again, and written back as a run directory resume takes; names from another rank that
// would lead out of the run directory are refused.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/sweep/run_transfer.h"
#include "engine/sweep/sweep_directory.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

TEST(RunTransfer, AWorkersRunArrivesOnRankZeroAsItsRunDirectoryAndResumesToTheSameNumbers) {
  const fs::path dir = test::freshDir("run-transfer");
  const fs::path worker = dir / "worker", rank0 = dir / "rank0";
  RunFileTracker tracker(worker);
  long messages = 0;
  RunOptions o = test::chainRun(worker, 40);
  o.checkpoint_every = 10;
  o.keep_checkpoints = 2;
  // At each checkpoint, what changed goes through a message into rank 0's copy.
  auto send = [&](long) {
    RunFiles changed, received;
    ASSERT_EQ(tracker.changes(changed), "");
    Json head;
    ASSERT_EQ(unpackMessage(packMessage({{"run", 3}}, changed), head, received), "");
    EXPECT_EQ(head["run"], 3);
    ASSERT_EQ(applyRunFiles(rank0, received), "");
    if (messages++ > 0) {
      for (const auto& f : changed.files)
        EXPECT_NE(f.name, "graph.json") << "a file that did not change is not sent again";
    }
  };
  o.on_checkpoint = send;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  send(40);
  EXPECT_EQ(messages, 4);  // episodes 10, 20, 30 and the end
  EXPECT_EQ(test::readText(rank0 / "episodes.csv"), test::readText(worker / "episodes.csv"));
  EXPECT_EQ(test::readText(rank0 / "events.jsonl"), test::readText(worker / "events.jsonl"));
  EXPECT_EQ(test::readText(rank0 / "run.json"), test::readText(worker / "run.json"));
  EXPECT_EQ(newestCheckpoint(rank0), 40);
  EXPECT_FALSE(fs::exists(rank0 / "checkpoints/episode-00000020.json"))
      << "checkpoints the worker pruned are pruned on rank 0";
  EXPECT_TRUE(fs::exists(rank0 / "checkpoints/episode-00000030.json"));

  // Back to a worker to go on: the files of rank 0's copy, resumed there to 60 episodes.
  RunFiles all, received;
  ASSERT_EQ(readRunFiles(rank0, all), "");
  Json head;
  ASSERT_EQ(unpackMessage(packMessage(Json::object(), all), head, received), "");
  ASSERT_EQ(applyRunFiles(dir / "again", received), "");
  ASSERT_EQ(test::resume(dir / "again", 60).code, kExitOk);
  ASSERT_EQ(test::runGraph(test::chainRun(dir / "solo", 60)).code, kExitOk);
  EXPECT_EQ(test::csvWithoutWallTime(dir / "again"), test::csvWithoutWallTime(dir / "solo"));
}

TEST(RunTransfer, MessagesNamingFilesOutsideTheRunDirectoryOrCutShortAreRefused) {
  for (const std::string name : {"../escape", "/etc/passwd", "a/../../b", "./x", ""}) {
    RunFiles f, back;
    f.files.push_back({name, -1, "data"});
    Json head;
    EXPECT_NE(unpackMessage(packMessage(Json::object(), f), head, back), "") << name;
  }
  RunFiles f, back;
  f.files.push_back({"run.json", 5, "data"});
  Json head;
  EXPECT_NE(unpackMessage(packMessage(Json::object(), f), head, back).find("bad offset"),
            std::string::npos)
      << "only the logs are sent in parts";
  f.files = {{"episodes.csv", -1, "episode,return\n"}};
  const std::string bytes = packMessage(Json::object(), f);
  EXPECT_NE(unpackMessage(bytes.substr(0, bytes.size() - 3), head, back), "");
  EXPECT_NE(unpackMessage(bytes + "x", head, back), "");
  EXPECT_EQ(unpackMessage(bytes, head, back), "");
}

}  // namespace
}  // namespace skygraph
