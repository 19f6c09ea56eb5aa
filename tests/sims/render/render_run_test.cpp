#include "sims/render/render_run.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/support/run_helpers.h"

namespace skygraph::render {
namespace {

namespace fs = std::filesystem;

bool isPng(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

// Width of a PNG from its IHDR chunk.
unsigned pngWidth(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char b[20] = {};
  in.read(reinterpret_cast<char*>(b), 20);
  return (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
}

TEST(RenderRun, DrawsTheLastEpisodeAsFramesAndAContactSheet) {
  const fs::path dir = test::freshDir("render-run");
  RenderOptions o;
  o.graph_file = test::sourceDir() / "graphs/humanoid/stand.json";
  o.frames_dir = dir;
  o.fps = 5;
  o.width = 160;
  o.height = 120;
  std::ostringstream out, err;
  ASSERT_EQ(renderRun(o, test::registry(), out, err), 0) << err.str();
  // 2 s at 5 frames a second, the start included.
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("frame-", 0) == 0) {
      ++frames;
      EXPECT_TRUE(isPng(e.path()));
    }
  EXPECT_GE(frames, 10);
  EXPECT_LE(frames, 11);
  EXPECT_TRUE(isPng(dir / "sheet.png"));
  EXPECT_NE(out.str().find("contact sheet"), std::string::npos);
}

TEST(RenderRun, ListedEpisodesEachGetTheirFramesAndSheet) {
  const fs::path dir = test::freshDir("render-run-listed");
  RenderOptions o;
  o.graph_file = test::sourceDir() / "graphs/humanoid/stand.json";
  o.frames_dir = dir;
  o.episodes = 3;
  o.draw = {0, 2};
  o.fps = 2;
  o.width = 80;
  o.height = 60;
  std::ostringstream out, err;
  ASSERT_EQ(renderRun(o, test::registry(), out, err), 0) << err.str();
  EXPECT_TRUE(isPng(dir / "episode-0" / "sheet.png"));
  EXPECT_TRUE(isPng(dir / "episode-2" / "frame-00000.png"));
  EXPECT_FALSE(fs::exists(dir / "episode-1"));
  EXPECT_NE(out.str().find("frames of episode 2 (return"), std::string::npos) << out.str();
}

TEST(RenderRun, SheetFromATimeShowsConsecutiveFrames) {
  RenderOptions o;
  o.graph_file = test::sourceDir() / "graphs/humanoid/stand.json";
  o.fps = 5;
  o.width = 80;
  o.height = 60;
  std::ostringstream out, err;
  const fs::path spread_dir = test::freshDir("render-run-spread");
  o.frames_dir = spread_dir;
  ASSERT_EQ(renderRun(o, test::registry(), out, err), 0) << err.str();
  // The 2 s episode has frames at 0, 0.2, ..., 2.0 s: from 1.6 s on there are three.
  o.frames_dir = test::freshDir("render-run-from");
  o.sheet_from = 1.6;
  ASSERT_EQ(renderRun(o, test::registry(), out, err), 0) << err.str();
  const unsigned spread = pngWidth(spread_dir / "sheet.png");
  const unsigned from = pngWidth(o.frames_dir / "sheet.png");
  // A sheet of n frames of width 80 with 2-pixel gaps around them is 82 n + 2 wide.
  EXPECT_EQ(spread, 82u * 8 + 2);
  EXPECT_EQ(from, 82u * 3 + 2);
}

TEST(RenderRun, AnEpisodeBeyondTheRunIsRefused) {
  RenderOptions o;
  o.graph_file = test::sourceDir() / "graphs/humanoid/stand.json";
  o.episodes = 2;
  o.draw = {5};
  std::ostringstream out, err;
  EXPECT_EQ(renderRun(o, test::registry(), out, err), 2);
  EXPECT_NE(err.str().find("--draw lists episode 5, but the run has episodes 0 to 1"),
            std::string::npos)
      << err.str();
}

TEST(RenderRun, AGraphWithNothingToDrawIsRefused) {
  const fs::path dir = test::freshDir("render-run-nothing");
  RenderOptions o;
  o.graph_file = test::sourceDir() / "graphs/tutorial/chain_walk.json";
  o.frames_dir = dir;
  std::ostringstream out, err;
  EXPECT_EQ(renderRun(o, test::registry(), out, err), 2);
  EXPECT_NE(err.str().find("nothing to render"), std::string::npos) << err.str();
}

TEST(RenderRun, AZeroSizeImageIsRefused) {
  RenderOptions o;
  o.graph_file = test::sourceDir() / "graphs/humanoid/stand.json";
  o.width = 0;
  std::ostringstream out, err;
  EXPECT_EQ(renderRun(o, test::registry(), out, err), 2);
  EXPECT_NE(err.str().find("image size 0x480 is empty"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace skygraph::render
