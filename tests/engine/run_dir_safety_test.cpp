// A run directory under hostile or unlucky conditions: module outputs named like the run's own
// files, symlinks planted in --out, folders that are not runs, two runs at once, a run killed
// before its first checkpoint, and an edited run.json.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "engine/core/graph.h"
#include "engine/file/graph_file.h"
#include "engine/run/run_directory.h"
#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

using test::chainRun;
using test::kChain;

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// The tutorial maze graph with NGnet's save_bfs set, its episodes cut to a few steps.
fs::path mazeWithSaveBfs(const fs::path& dir, const std::string& save_bfs) {
  Json g = Json::parse(test::readText(test::sourceDir() / "graphs/tutorial/maze2d_radial.json"));
  for (Json& n : g["nodes"])
    if (n["id"] == "bf") n["params"] = {{"save_bfs", save_bfs}};
  g["params"]["max_time"]["value"] = 0.3;
  const fs::path file = dir / "maze.json";
  writeText(file, g.dump(1));
  return file;
}

TEST(RunDirSafety, ModuleOutputNamedLikeARunFileIsRefusedAtLoad) {
  const fs::path dir = test::freshDir("rds-names");
  for (const char* name : {"episodes.csv", "graph.json", "run.json", "events.jsonl", "run.lock",
                           "checkpoints/episode-00000000.json", "graph.json.tmp", "./run.json",
                           "sub/../episodes.csv", "checkpoints"}) {
    const fs::path file = mazeWithSaveBfs(dir, name);
    LoadResult r = loadGraphFile(file, test::registry());
    ASSERT_FALSE(r.ok()) << name;
    ASSERT_EQ(r.problems.size(), 1u) << name;
    EXPECT_NE(r.problems[0].message.find("is a file or folder of the run itself"),
              std::string::npos)
        << r.problems[0].message;
    EXPECT_GT(r.problems[0].pos.line, 0) << name;
  }
  // A name of its own is fine, in a subfolder too.
  EXPECT_TRUE(loadGraphFile(mazeWithSaveBfs(dir, "out/bfs.json"), test::registry()).ok());
}

TEST(RunDirSafety, ModuleOutputIsWrittenAndNeverThroughASymlink) {
  const fs::path dir = test::freshDir("rds-out-link");
  RunOptions o;
  o.graph_file = mazeWithSaveBfs(dir, "out/bfs.json");
  o.out_dir = dir / "run";
  o.episodes = 1;
  auto r = test::runGraph(o);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "run/out/bfs.json"));

  // A folder on the way that is a symlink out of the run directory: nothing is written there.
  Graph g(test::registry());
  const fs::path run = dir / "run2", outside = dir / "outside";
  fs::create_directories(run);
  fs::create_directories(outside);
  fs::create_directory_symlink(outside, run / "link");
  g.setRunDirectory(run);
  std::string why;
  EXPECT_FALSE(g.writeOutput("link/bfs.json", "{}", why));
  EXPECT_NE(why.find("symbolic link"), std::string::npos) << why;
  EXPECT_FALSE(g.writeOutput("episodes.csv", "x", why));
  EXPECT_TRUE(fs::is_empty(outside));
  // A symlink at the file itself is replaced, not written through.
  writeText(outside / "target", "keep");
  fs::create_symlink(outside / "target", run / "bfs.json");
  ASSERT_TRUE(g.writeOutput("bfs.json", "new", why)) << why;
  EXPECT_EQ(test::readText(outside / "target"), "keep");
  EXPECT_FALSE(fs::is_symlink(run / "bfs.json"));
}

TEST(RunDirSafety, SymlinksPlantedInOutAreNeverFollowed) {
  const fs::path dir = test::freshDir("rds-planted");
  const fs::path outside = dir / "outside";
  fs::create_directories(outside);
  writeText(outside / "events", "precious\n");
  writeText(outside / "graph", "precious\n");
  // events.jsonl and graph.json.tmp lead elsewhere: replaced by files of the run's own.
  const fs::path out = dir / "run";
  fs::create_directories(out);
  fs::create_symlink(outside / "events", out / "events.jsonl");
  fs::create_symlink(outside / "graph", out / "graph.json.tmp");
  auto r = test::runGraph(chainRun(out, 5));
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(test::readText(outside / "events"), "precious\n");
  EXPECT_EQ(test::readText(outside / "graph"), "precious\n");
  EXPECT_FALSE(fs::is_symlink(out / "events.jsonl"));
  EXPECT_NE(test::readText(out / "events.jsonl").find("run_start"), std::string::npos);

  // checkpoints/ leading elsewhere: refused.
  const fs::path out2 = dir / "run2";
  fs::create_directories(out2);
  fs::create_directory_symlink(outside, out2 / "checkpoints");
  r = test::runGraph(chainRun(out2, 5));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("checkpoints is a symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(outside), fs::directory_iterator()), 2);

  // A dangling episodes.csv: refused, nothing created where it points.
  const fs::path out3 = dir / "run3";
  fs::create_directories(out3);
  fs::create_symlink(outside / "created", out3 / "episodes.csv");
  r = test::runGraph(chainRun(out3, 5));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_FALSE(fs::exists(outside / "created"));
}

TEST(RunDirSafety, ResumeNeverTruncatesThroughASymlinkedLog) {
  const fs::path dir = test::freshDir("rds-resume-link");
  const fs::path run = dir / "run";
  ASSERT_EQ(test::runGraph(chainRun(run, 10)).code, kExitOk);
  const std::string rows = test::readText(run / "episodes.csv");
  fs::rename(run / "episodes.csv", dir / "elsewhere.csv");
  fs::create_symlink(dir / "elsewhere.csv", run / "episodes.csv");
  // Each checkpoint counts fewer bytes than the file has: a resume would truncate it.
  auto r = test::resume(run, 20);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("episodes.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(test::readText(dir / "elsewhere.csv"), rows);
}

TEST(RunDirSafety, OutAtAFolderThatIsNotARunIsRefused) {
  const fs::path dir = test::freshDir("rds-not-a-run");
  writeText(dir / "notes.txt", "mine\n");
  // Even the graph's own folder, as `run g.json --out .` next to it would be.
  fs::copy_file(kChain, dir / "graph.json");
  auto r = test::runGraph(chainRun(dir, 5));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("is not empty and is not a run directory (it holds 'notes.txt')"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(test::readText(dir / "notes.txt"), "mine\n");
  EXPECT_EQ(test::readText(dir / "graph.json"), test::readText(kChain));
  EXPECT_FALSE(fs::exists(dir / "run.lock"));
  EXPECT_FALSE(fs::exists(dir / "checkpoints"));
}

TEST(RunDirSafety, ASecondRunOnTheSameOutIsRefused) {
  const fs::path dir = test::freshDir("rds-twice");
  std::string error;
  // The first run holds the directory (as a run in progress would)...
  auto held = RunDirectory::forNewRun(dir / "run", error);
  ASSERT_TRUE(held) << error;
  // ... so a second one, and a resume, are refused and leave its files alone.
  auto r = test::runGraph(chainRun(dir / "run", 5));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("another skygraph-run is using"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "run/episodes.csv"));
  held.reset();
  // Released when the first one ends.
  EXPECT_EQ(test::runGraph(chainRun(dir / "run", 5)).code, kExitOk);
  held = RunDirectory::forResume(dir / "run", error);
  ASSERT_TRUE(held) << error;
  auto res = test::resume(dir / "run", 10);
  EXPECT_EQ(res.code, kExitBadInput);
  EXPECT_NE(res.err.find("another skygraph-run is using"), std::string::npos) << res.err;
}

TEST(RunDirSafety, ARunKilledBeforeItsFirstCheckpointCanBeStartedAgain) {
  const fs::path dir = test::freshDir("rds-early-kill");
  const fs::path run = dir / "run";
  ASSERT_EQ(test::runGraph(chainRun(run, 5)).code, kExitOk);
  // What a run killed during its setup leaves: its files, no checkpoint.
  fs::remove_all(run / "checkpoints");
  Json meta = Json::parse(test::readText(run / "run.json"));
  meta["arguments"] = {"run", kChain.string(), "--episodes", "5", "--out", run.string()};
  writeText(run / "run.json", meta.dump());
  auto r = test::resume(run, std::nullopt);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(
      r.err.find("has no checkpoint to resume from: the run stopped before its first "
                 "episode. Start it again (the same --out is taken) with:\n  skygraph-run run " +
                 kChain.string() + " --episodes 5 --out " + run.string()),
      std::string::npos)
      << r.err;
  // And that is taken: the run starts again in the same folder.
  const fs::path whole = dir / "whole";
  ASSERT_EQ(test::runGraph(chainRun(whole, 5)).code, kExitOk);
  auto again = test::runGraph(chainRun(run, 5));
  ASSERT_EQ(again.code, kExitOk) << again.err;
  EXPECT_EQ(test::csvWithoutWallTime(run), test::csvWithoutWallTime(whole));
}

TEST(RunDirSafety, EveryRunHasACheckpointBeforeItsFirstEpisode) {
  const fs::path dir = test::freshDir("rds-ck0");
  RunOptions o = chainRun(dir, 3);
  o.keep_checkpoints = 5;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  EXPECT_TRUE(fs::exists(dir / "checkpoints/episode-00000000.json"));
}

TEST(RunDirSafety, KeepCheckpointsZeroInRunJsonIsRefused) {
  const fs::path dir = test::freshDir("rds-keep0");
  RunOptions o = chainRun(dir, 20);
  o.checkpoint_every = 5;
  ASSERT_EQ(test::runGraph(o).code, kExitOk);
  for (const Json& bad : {Json(0), Json(-1), Json("3"), Json(2.5), Json(4294967296)}) {
    Json meta = Json::parse(test::readText(dir / "run.json"));
    meta["keep_checkpoints"] = bad;
    writeText(dir / "run.json", meta.dump());
    auto r = test::resume(dir, 30);
    EXPECT_EQ(r.code, kExitBadInput) << bad;
    EXPECT_NE(r.err.find("\"keep_checkpoints\" must be a whole number >= 1"), std::string::npos)
        << r.err;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "checkpoints"), fs::directory_iterator()),
              3);
  }
  RunOptions zero = chainRun(test::freshDir("rds-keep0-run"), 5);
  zero.keep_checkpoints = 0;
  EXPECT_EQ(test::runGraph(zero).code, kExitBadInput);
}

}  // namespace
}  // namespace skygraph
