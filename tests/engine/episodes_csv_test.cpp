// Following a growing episodes.csv: only whole rows are read, each once; a file cut back (a
// resumed run) is read again from its start; a bad row is named by file and line.
#include "engine/run/episodes_csv.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/run_helpers.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& file, const std::string& text, bool append = true) {
  std::ofstream(file, append ? std::ios::app : std::ios::trunc) << text;
}

TEST(EpisodesCsvTail, ReadsWholeRowsOnceAndStartsOverWhenTheFileIsCutBack) {
  const fs::path dir = test::freshDir("episodes-tail");
  EpisodesCsvTail tail(dir);
  std::vector<EpisodeRow> rows;
  bool restarted = true;
  EXPECT_EQ(tail.read(rows, restarted), "");  // no file yet: nothing, no error
  EXPECT_TRUE(rows.empty());
  EXPECT_FALSE(restarted);

  const fs::path csv = dir / "episodes.csv";
  write(csv, "episode,return,steps,actions,sim_time,wall_time\n0,0.5,10,3,1,0.01\n1,0.2");
  EXPECT_EQ(tail.read(rows, restarted), "");
  ASSERT_EQ(rows.size(), 1u);  // the second row is still being written
  EXPECT_EQ(rows[0].ret, 0.5);
  EXPECT_EQ(rows[0].steps, 10);
  write(csv, "5,20,6,2,0.02\n2,0.7,30,9,3,0.03\n");
  rows.clear();
  EXPECT_EQ(tail.read(rows, restarted), "");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].episode, 1);
  EXPECT_EQ(rows[0].ret, 0.25);
  EXPECT_EQ(rows[1].ret, 0.7);
  EXPECT_EQ(tail.rowsRead(), 3);
  rows.clear();
  EXPECT_EQ(tail.read(rows, restarted), "");
  EXPECT_TRUE(rows.empty());  // nothing new

  // Resumed from a checkpoint after episode 0: the file is cut back, then grows again.
  write(csv, "episode,return,steps,actions,sim_time,wall_time\n0,0.5,10,3,1,0.01\n", false);
  EXPECT_EQ(tail.read(rows, restarted), "");
  EXPECT_TRUE(restarted);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(tail.rowsRead(), 1);

  // Cut back and grown again past where the last read stopped: read again from the start.
  write(csv, "1,0.1,10,3,2,0.02\n2,0.3,10,3,3,0.03\n3,0.4,10,3,4,0.04\n", true);
  rows.clear();
  EXPECT_EQ(tail.read(rows, restarted), "");
  ASSERT_EQ(rows.size(), 3u);
  write(csv,
        "episode,return,steps,actions,sim_time,wall_time\n0,0.5,10,3,1,0.01\n"
        "1,0.95,10,3,2,0.02\n2,0.8,10,3,3,0.03\n3,0.6,10,3,4,0.04\n4,0.6,10,3,5,0.05\n",
        false);
  rows.clear();
  EXPECT_EQ(tail.read(rows, restarted), "");
  EXPECT_TRUE(restarted);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[1].ret, 0.95);
  EXPECT_EQ(tail.rowsRead(), 5);

  write(csv, "5,x,1,1,1,1\n");
  rows.clear();
  EXPECT_EQ(tail.read(rows, restarted), csv.string() + ":7: return 'x' is not a number");
  EXPECT_TRUE(rows.empty());
  EXPECT_FALSE(restarted);

  write(csv, "garbage\n", false);
  EpisodesCsvTail other(dir);
  EXPECT_EQ(other.read(rows, restarted),
            csv.string() + ":1: the header is not episode,return,steps,actions,sim_time,wall_time");
}

}  // namespace
}  // namespace skygraph
