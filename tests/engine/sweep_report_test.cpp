// skygraph-run report through the real binary: a page per thesis figure (two sweeps of one
// figure share it) whose claim lines, numbers and window means are those of summary.json, the
// figure drawn by skygraph-plot from beside skygraph-run, the page's note when it is missing,
// an incomplete sweep marked as such, and a directory that is no sweep refused whole.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <sstream>

#include "engine/core/json_value.h"
#include "tests/support/cli.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

using test::runCli;

const std::string kChain = (test::sourceDir() / "graphs/tutorial/chain_walk.json").string();

fs::path writeSweep(const fs::path& dir, const std::string& name, const std::string& seeds) {
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".sweep.json");
  std::ofstream(file) << R"({"skygraph_sweep": 1, "name": ")" << name << R"(",
  "description": "step sizes of the chain walk", "figure": "9.2",
  "conditions": [
    {"id": "alpha", "graph": ")"
                      << kChain << R"(", "grid": {"alpha": [0.05, 0.2]}},
    {"id": "noslip", "graph": ")"
                      << kChain << R"(", "set": {"slip": 0}}],
  "seeds": )" << seeds << R"(, "episodes": 30, "checkpoint_every": 10,
  "summary": {"windows": [[0, 9], [20, 29]]},
  "claims": [
    {"text": "no slip above alpha 0.2", "thesis": "slip slows learning", "condition": "noslip", "above": "alpha-0.2", "episodes": [20, 29]},
    {"text": "alpha 0.05 reaches 5", "thesis": "returns grow large", "condition": "alpha-0.05", "at_least": 5, "episodes": [20, 29]}
  ]})";
  return file;
}

std::string number(double v) {
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

#ifdef SKYGRAPH_HAVE_PLOT
// The PNG's width from its IHDR chunk, or 0 when the file is no PNG.
unsigned pngWidth(const fs::path& file) {
  const std::string b = test::readText(file);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0) return 0;
  unsigned w = 0;
  for (int i = 16; i < 20; ++i)
    w = (w << 8) | static_cast<unsigned char>(b[static_cast<size_t>(i)]);
  return w;
}
#endif

// Two sweeps of figure 9.2, run once for all the tests of a process (runCli needs a test
// running), in a folder of the test's own.
class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    static const bool made = [] {
      dir_ = test::freshDirOfThisTest("sweep-report");
      for (const auto& [name, seeds] :
           {std::pair{"one", "[1, 2, 3]"}, std::pair{"two", "[4, 5]"}}) {
        const fs::path file = writeSweep(dir_, name, seeds);
        if (runCli({"sweep", file.string(), "--out", (dir_ / name).string()}).code != 0)
          return false;
        if (runCli({"summarize", (dir_ / name).string()}).code != 1) return false;  // a claim fails
      }
      return true;
    }();
    ASSERT_TRUE(made);
  }
  static fs::path dir_;
};
fs::path Report::dir_;

TEST_F(Report, APagePerFigureWithTheSummarysNumbersAndVerdicts) {
  const fs::path out = dir_ / "report";
  auto r =
      runCli({"report", (dir_ / "one").string(), (dir_ / "two").string(), "--out", out.string()});
#ifdef SKYGRAPH_HAVE_PLOT
  EXPECT_EQ(r.code, 1) << r.err;  // written, and a claim does not hold
#endif
  EXPECT_NE(r.out.find("report of 2 sweeps on 1 page"), std::string::npos) << r.out;
  const std::string index = test::readText(out / "index.md");
  EXPECT_NE(index.find("| [Figure 9.2](figure-9.2.md) | one; two | 2 of 4 hold | complete |"),
            std::string::npos)
      << index;
  const std::string page = test::readText(out / "figure-9.2.md");
  EXPECT_NE(page.find("# Figure 9.2\n"), std::string::npos);
  EXPECT_NE(page.find("## Figure 9.2: one\n\nstep sizes of the chain walk"), std::string::npos)
      << page;
  EXPECT_NE(page.find("## Figure 9.2: two\n"), std::string::npos);
  for (const char* name : {"one", "two"}) {
    SCOPED_TRACE(name);
    const Json summary = Json::parse(test::readText(dir_ / name / "summary" / "summary.json"));
    const std::string section = page.substr(page.find(std::string("## Figure 9.2: ") + name));
    for (const Json& c : summary["claims"]) {
      const std::string verdict = c["holds"].get<bool>() ? "holds" : "does not hold";
      EXPECT_NE(section.find("- **" + verdict + "**: " + c["text"].get<std::string>() +
                             "\n  - Thesis: \"" + c["thesis"].get<std::string>() +
                             "\"\n  - Measured: " + c["numbers"].get<std::string>() + "\n"),
                std::string::npos)
          << c.dump();
    }
    EXPECT_TRUE(summary["claims"][0]["holds"].get<bool>());
    EXPECT_FALSE(summary["claims"][1]["holds"].get<bool>());
    for (const auto& [id, c] : summary["conditions"].items()) {
      std::string row =
          "| " + id + " | " + (std::string(name) == "one" ? "3 of 3" : "2 of 2") + " |";
      for (const Json& w : c["windows"])
        row += " " + number(w["mean"].get<double>()) + " ± " + number(w["ci95"].get<double>()) +
               " (" + std::to_string(w["seeds"].get<int>()) + ") |";
      EXPECT_NE(section.find(row + "\n"), std::string::npos) << row;
    }
  }
#ifdef SKYGRAPH_HAVE_PLOT
  EXPECT_NE(page.find("![Figure 9.2: one](figure-9.2-1.png)"), std::string::npos);
  EXPECT_NE(page.find("![Figure 9.2: two](figure-9.2-2.png)"), std::string::npos);
  EXPECT_EQ(pngWidth(out / "figure-9.2-1.png"), 1200u);
  EXPECT_EQ(pngWidth(out / "figure-9.2-2.png"), 1200u);
#else
  EXPECT_EQ(r.code, 3) << r.err;  // built without the app: no skygraph-plot, no figures
  EXPECT_NE(page.find("**No figure:** skygraph-plot was not found beside skygraph-run"),
            std::string::npos);
#endif
}

TEST_F(Report, WithoutSkygraphPlotTheTextIsWrittenAndSaysSo) {
  // skygraph-run looks for skygraph-plot beside its own file: a copy elsewhere has none.
  const fs::path alone = test::freshDir("sweep-report-alone");
  fs::copy_file(SKYGRAPH_RUN_BINARY, alone / "skygraph-run");
  fs::permissions(alone / "skygraph-run", fs::perms::owner_all);
  const fs::path out = alone / "report";
  const std::string cmd = test::shellQuote((alone / "skygraph-run").string()) + " report " +
                          test::shellQuote((dir_ / "one").string()) + " --out " +
                          test::shellQuote(out.string()) + " >/dev/null 2>" +
                          test::shellQuote((alone / "err").string());
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const std::string err = test::readText(alone / "err");
  EXPECT_NE(err.find((alone / "skygraph-plot").string() +
                     " is missing: the report is written without its figures"),
            std::string::npos)
      << err;
  const std::string page = test::readText(out / "figure-9.2.md");
  EXPECT_NE(page.find("**No figure:** skygraph-plot was not found beside skygraph-run (" +
                      (alone / "skygraph-plot").string() + ")"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("- **holds**: no slip above alpha 0.2"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "figure-9.2.png"));
  EXPECT_TRUE(fs::exists(out / "index.md"));
  fs::remove_all(alone);
}

TEST_F(Report, AnIncompleteSweepIsReportedAsFarAsItGoes) {
  // Seed 2 of alpha-0.05 stopped after 12 of its 30 episodes.
  const fs::path part = dir_ / "part";
  fs::remove_all(part);
  fs::copy(dir_ / "one", part, fs::copy_options::recursive);
  const fs::path csv = part / "alpha-0.05" / "seed-2" / "episodes.csv";
  std::istringstream rows(test::readText(csv));
  std::string line, kept;
  for (int n = 0; n < 13 && std::getline(rows, line); ++n) kept += line + "\n";
  std::ofstream(csv, std::ios::trunc) << kept;
  const fs::path out = dir_ / "report-part";
  auto r = runCli({"report", part.string(), "--out", out.string()});
#ifdef SKYGRAPH_HAVE_PLOT
  EXPECT_EQ(r.code, 1) << r.err;
#endif
  EXPECT_NE(r.out.find("(some sweeps are incomplete)"), std::string::npos) << r.out;
  const std::string page = test::readText(out / "figure-9.2.md");
  EXPECT_NE(page.find("**Incomplete:** 8 of 9 runs have all 30 episodes; the numbers below are of "
                      "what is there. Missing or short: alpha-0.05 seed 2;"),
            std::string::npos)
      << page;
  // The window the short run reached counts it; the one it did not, not.
  const size_t at = page.find("| alpha-0.05 | 2 of 3 | ");
  ASSERT_NE(at, std::string::npos) << page;
  const std::string row = page.substr(at, page.find('\n', at) - at);
  const size_t first = row.find(" (3) | "), second = row.find(" (2) |");
  EXPECT_TRUE(first != std::string::npos && second != std::string::npos && first < second) << row;
  EXPECT_NE(test::readText(out / "index.md").find("| **incomplete** |"), std::string::npos);
}

TEST_F(Report, ASweepOfNoFigureHasAPageOfItsOwn) {
  const fs::path plain = dir_ / "plain";
  fs::remove_all(plain);
  fs::copy(dir_ / "one", plain, fs::copy_options::recursive);
  Json held = Json::parse(test::readText(plain / "sweep.json"));
  held["source"].erase("figure");
  std::ofstream(plain / "sweep.json", std::ios::trunc) << held.dump(2);
  const fs::path out = dir_ / "report-plain";
  auto r = runCli({"report", plain.string(), (dir_ / "two").string(), "--out", out.string()});
  EXPECT_NE(r.out.find("report of 2 sweeps on 2 pages"), std::string::npos) << r.out << r.err;
  const std::string page = test::readText(out / "sweep-plain.md");
  EXPECT_EQ(page.rfind("# one\n\n[Index](index.md)\n\nstep sizes of the chain walk", 0), 0u)
      << page;
  const std::string index = test::readText(out / "index.md");
  EXPECT_NE(index.find("| [sweep-plain](sweep-plain.md) | one | 1 of 2 hold | complete |"),
            std::string::npos)
      << index;
  EXPECT_NE(index.find("| [Figure 9.2](figure-9.2.md) | two | 1 of 2 hold | complete |"),
            std::string::npos)
      << index;
}

TEST_F(Report, ADirectoryThatIsNoSweepIsRefusedAndNothingIsWritten) {
  const fs::path out = dir_ / "report-bad";
  auto r = runCli({"report", (dir_ / "one").string(), dir_.string(), "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(dir_.string() + " has no sweep.json: it is not a sweep directory"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(runCli({"report", (dir_ / "one").string()}).code, 2);  // no --out
  EXPECT_EQ(runCli({"report", "--out", out.string()}).code, 2);    // no DIR
}

}  // namespace
}  // namespace skygraph
