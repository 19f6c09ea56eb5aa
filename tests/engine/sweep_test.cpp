// Sweeps through the real skygraph-run: the file's checks, runs equal to `skygraph-run run`
// whatever the number of jobs, resume after Ctrl-C, the directory rules, and the summary's
// numbers against ones computed here from the runs' own files.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "engine/run/episodes_csv.h"
#include "engine/sweep/slurm_time.h"
#include "engine/sweep/sweep_directory.h"
#include "engine/sweep/sweep_summary.h"
#include "tests/support/cli.h"
#include "tests/support/processes.h"

namespace skygraph {
namespace {

namespace fs = std::filesystem;

using test::runCli;

const std::string kChain = (test::sourceDir() / "graphs/tutorial/chain_walk.json").string();

// A sweep over the chain walk: two step sizes (a grid) and a condition without slip.
std::string chainSweep(long episodes, const std::string& extra = "") {
  return R"({
  "skygraph_sweep": 1,
  "name": "chain walk",
  "description": "step sizes",
  "conditions": [
    {"id": "alpha", "graph": ")" + kChain + R"(", "grid": {"alpha": [0.05, 0.2]}},
    {"id": "noslip", "graph": ")" + kChain + R"(", "set": {"slip": 0}}
  ],
  "seeds": [1, 2, 3],
  "episodes": )" + std::to_string(episodes) + R"(,
  "checkpoint_every": 10,
  "summary": {"windows": [[0, 9], [20, 29]], "filter_episodes": 5})" + extra + R"(
})";
}

fs::path writeFile(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

using test::csvWithoutWallTime;

TEST(Sweep, BadFilesAreRefusedNamingFileLineAndColumn) {
  const fs::path dir = test::freshDir("sweep-bad");
  struct Case {
    std::string text, expect;
  };
  const std::string head = R"({"skygraph_sweep": 1, "name": "x", "episodes": 5, "seeds": [1],)";
  const std::string cond = R"("conditions": [{"id": "a", "graph": ")" + kChain + R"("}])";
  const std::vector<Case> cases = {
      {R"({"skygraph_sweep": 1, "name": "x", "episodes": 0, "seeds": [1], )" + cond + "}",
       ":1:48: \"episodes\" must be a whole number >= 1, not 0"},
      {R"({"skygraph_sweep": 1, "name": "x", "episodes": 5, "seeds": [1, 2, 1], )" + cond + "}",
       "seed 1 is listed twice"},
      {head + R"( "conditions": [{"id": "a", "graph": ")" + kChain +
           R"(", "set": {"alpah": 0.1}}]})",
       "condition 'a': " + kChain + ": --set alpah: the graph has no parameter 'alpah' (did you mean 'alpha'?)"},
      {head + R"( "conditions": [{"id": "a", "graph": "no/such.json"}]})",
       "condition 'a': "},
      {head + R"( "conditions": [{"id": "a", "graph": "g"}, {"id": "a", "graph": "g"}]})",
       "condition id 'a' is used twice"},
      {head + R"( "conditions": [{"id": "../up", "graph": "g"}]})", "must be a folder name"},
      {head + cond + R"(, "claims": [{"text": "t", "thesis": "q", "condition": "b", "above": "a", "episodes": [0, 1]}]})",
       "no condition 'b' in this sweep"},
      {head + cond + R"(, "claims": [{"text": "t", "thesis": "q", "condition": "a", "at_least": 1, "episodes": [0, 9]}]})",
       "episode 9 is past the sweep's 5 episodes (0-4)"},
      {head + cond + R"(, "colour": 1})", "unknown key \"colour\""},
      {R"({"skygraph": 1, "nodes": []})", "\"skygraph_sweep\": 1 is missing"},
      {"{\"skygraph_sweep\": 1,\n  \"name\": }", ":2:11:"},
      {head + cond + ",\n \"slurm\": {\"runs_per_task\": 0}}",
       ":2:29: \"runs_per_task\" must be a whole number from 1 to 100000, not 0"},
      {head + cond + ",\n \"slurm\": {\"runs_per_task\": 2.5}}", ":2:29: \"runs_per_task\" must be"},
      {head + cond + ",\n \"slurm\": {\"time\": \"1:75:00\"}}",
       ":2:20: \"time\" is one run's time limit as sbatch --time reads it"},
      {head + cond + R"(, "slurm": {"time": "0"}})", "not '0'"},
      {head + cond + R"(, "slurm": {"memory": "2GB"}})", "\"memory\" is one run's memory"},
      {head + cond + R"(, "slurm": {"runs": 2}})", "unknown key \"runs\" (\"slurm\" has time, memory, runs_per_task)"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path f = writeFile(dir, "case" + std::to_string(i) + ".sweep.json", cases[i].text);
    auto r = runCli({"sweep", f.string(), "--out", (dir / "out").string()});
    EXPECT_EQ(r.code, 2) << cases[i].text;
    EXPECT_NE(r.err.find(f.string() + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(cases[i].expect), std::string::npos) << cases[i].expect << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "nothing is written for a refused sweep";
  }
}

TEST(Sweep, EveryShippedSweepFileIsValid) {
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(test::sourceDir() / "graphs/sweeps")) {
    if (e.path().filename().string().find(".sweep.json") == std::string::npos) continue;
    ++files;
    auto r = runCli({"validate", e.path().string()});
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
    EXPECT_NE(r.out.find(": ok ("), std::string::npos) << r.out;
  }
  EXPECT_GE(files, 11u) << "figure 4.4 twice, 4.5-4.12, and the first 200 humanoid episodes";
}

TEST(Sweep, EachRunEqualsSkygraphRunWhateverTheNumberOfJobs) {
  const fs::path dir = test::freshDir("sweep-equal");
  const fs::path file = writeFile(dir, "chain.sweep.json", chainSweep(30));
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = dir / (std::string("jobs") + jobs);
    auto r = runCli({"sweep", file.string(), "--jobs", jobs, "--out", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    for (const auto& [cond, set] : std::vector<std::pair<std::string, std::string>>{
             {"alpha-0.05", "alpha=0.05"}, {"alpha-0.2", "alpha=0.2"}, {"noslip", "slip=0"}})
      for (const char* seed : {"1", "2", "3"}) {
        const fs::path solo = dir / ("solo-" + cond + "-" + seed);
        if (!fs::exists(solo)) {
          ASSERT_EQ(runCli({"run", kChain, "--seed", seed, "--episodes", "30", "--set", set,
                            "--out", solo.string()})
                        .code,
                    0);
        }
        const fs::path run = out / cond / (std::string("seed-") + seed);
        EXPECT_EQ(episodeReturns(run).size(), 30u) << run;
        EXPECT_EQ(csvWithoutWallTime(run), csvWithoutWallTime(solo)) << run;
      }
    const Json status = Json::parse(test::readText(out / "status.json"));
    EXPECT_EQ(status["runs_done"], 9);
    EXPECT_EQ(status["episodes_done"], 270);
    EXPECT_EQ(status["finished"], true);
  }
  // Run again: nothing to do, nothing changed.
  const fs::path out = dir / "jobs2";
  const auto before = csvWithoutWallTime(out / "noslip" / "seed-2");
  auto again = runCli({"sweep", file.string(), "--out", out.string()});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("9 done already"), std::string::npos) << again.out;
  EXPECT_EQ(csvWithoutWallTime(out / "noslip" / "seed-2"), before);
}

TEST(Sweep, InterruptedSweepStopsAtCheckpointsAndResumesToTheSameNumbers) {
  const fs::path dir = test::freshDir("sweep-interrupt");
  // Two runs, long enough that Ctrl-C lands while both go on, and a third that waits.
  const fs::path file = writeFile(dir, "chain.sweep.json", R"({"skygraph_sweep": 1,
    "name": "chain walk", "episodes": 200000, "seeds": [1, 2, 3], "checkpoint_every": 1000,
    "conditions": [{"id": "alpha", "graph": ")" + kChain + R"(", "grid": {"alpha": [0.05]}}]})");
  const fs::path out = dir / "out";
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(SKYGRAPH_RUN_BINARY, "skygraph-run", "sweep", file.c_str(), "--jobs", "2", "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Until the first two runs have written rows.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline &&
         (test::readText(out / "alpha-0.05" / "seed-1" / "episodes.csv").size() < 2000 ||
          test::readText(out / "alpha-0.05" / "seed-2" / "episodes.csv").size() < 2000))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(test::interruptAndWait(pid), 130);
  EXPECT_FALSE(fs::exists(out / "alpha-0.05" / "seed-3" / "run.json")) << "no run starts after Ctrl-C";
  // A whole run writes about 6.6 MB.
  EXPECT_LT(test::readText(out / "alpha-0.05" / "seed-1" / "episodes.csv").size(), 3300000u)
      << "Ctrl-C stopped the runs before their end";
  auto resumed = runCli({"sweep", file.string(), "--jobs", "2", "--out", out.string()});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const fs::path solo = dir / "solo";
  ASSERT_EQ(runCli({"run", kChain, "--seed", "1", "--episodes", "200000", "--set", "alpha=0.05",
                    "--out", solo.string()})
                .code,
            0);
  EXPECT_EQ(csvWithoutWallTime(out / "alpha-0.05" / "seed-1"), csvWithoutWallTime(solo));
}

pid_t startSweepInBackground(const fs::path& file, const fs::path& out, const char* jobs) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(SKYGRAPH_RUN_BINARY, "skygraph-run", "sweep", file.c_str(), "--jobs", jobs, "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

void waitForCheckpoint(const fs::path& run, long at_least) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && newestCheckpoint(run) < at_least)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(newestCheckpoint(run), at_least) << "the run did not get that far in a minute";
}

int exitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string longChainSweep() {
  return R"({"skygraph_sweep": 1, "name": "chain walk", "episodes": 60000, "seeds": [1, 2],
    "checkpoint_every": 1000,
    "conditions": [{"id": "alpha", "graph": ")" + kChain + R"(", "grid": {"alpha": [0.05]}}]})";
}

fs::path soloRun(const fs::path& dir, int seed) {
  const fs::path solo = dir / ("solo-" + std::to_string(seed));
  EXPECT_EQ(runCli({"run", kChain, "--seed", std::to_string(seed), "--episodes", "60000", "--set",
                    "alpha=0.05", "--out", solo.string()})
                .code,
            0);
  return solo;
}

// The episode the run's last resume started from (events.jsonl), or -1.
long resumedFrom(const fs::path& run) {
  std::istringstream events(test::readText(run / "events.jsonl"));
  long from = -1;
  for (std::string line; std::getline(events, line);) {
    const Json e = Json::parse(line, nullptr, false);
    if (e.is_object() && e.value("type", "") == "resume") from = e.value("from_episode", -1L);
  }
  return from;
}

TEST(Sweep, AWorkerKilledMidRunLosesOnlyTheEpisodesSinceItsCheckpoint) {
  const fs::path dir = test::freshDir("sweep-kill-worker");
  const fs::path file = writeFile(dir, "chain.sweep.json", longChainSweep());
  const fs::path out = dir / "out";
  const fs::path run = out / "alpha-0.05" / "seed-1";
  const pid_t sweep = startSweepInBackground(file, out, "1");
  waitForCheckpoint(run, 3000);
  const std::vector<pid_t> workers = test::childrenOf(sweep);
  ASSERT_EQ(workers.size(), 1u) << "one job: one worker";
  kill(workers[0], SIGKILL);
  // Its newest checkpoint once it is dead: what the resume must start from.
  waitpid(workers[0], nullptr, WNOHANG);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const long kept = newestCheckpoint(run);
  EXPECT_EQ(exitCode(sweep), 3) << "a killed run is a failed run";
  const Json failures = Json::parse(test::readText(out / "failures.json"));
  ASSERT_EQ(failures.size(), 1u) << failures.dump();
  EXPECT_EQ(failures[0]["seed"], 1);
  EXPECT_EQ(failures[0]["error"], "killed by signal 9");
  EXPECT_EQ(newestCheckpoint(out / "alpha-0.05" / "seed-2"), 60000) << "the other run went on";

  auto again = runCli({"sweep", file.string(), "--jobs", "1", "--out", out.string()});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("1 done already"), std::string::npos) << again.out;
  EXPECT_EQ(resumedFrom(run), kept) << "the resume starts at the newest checkpoint";
  EXPECT_GE(kept, 3000);
  EXPECT_EQ(csvWithoutWallTime(run), csvWithoutWallTime(soloRun(dir, 1)));
}

TEST(Sweep, ASweepKilledOutrightTakesItsWorkersWithItAndResumesToTheSameNumbers) {
  const fs::path dir = test::freshDir("sweep-kill-all");
  const fs::path file = writeFile(dir, "chain.sweep.json", longChainSweep());
  const fs::path out = dir / "out";
  const pid_t sweep = startSweepInBackground(file, out, "2");
  waitForCheckpoint(out / "alpha-0.05" / "seed-1", 2000);
  waitForCheckpoint(out / "alpha-0.05" / "seed-2", 2000);
  const std::vector<pid_t> workers = test::childrenOf(sweep);
  ASSERT_EQ(workers.size(), 2u);
  kill(sweep, SIGKILL);
  EXPECT_EQ(exitCode(sweep), -1);
  // No run goes on writing into the directories the next sweep resumes.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto alive = [&] {
    return std::any_of(workers.begin(), workers.end(), [](pid_t w) {
      const std::string stat = test::readText(fs::path("/proc") / std::to_string(w) / "stat");
      return !stat.empty() && stat.find(") Z") == std::string::npos;
    });
  };
  while (alive() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FALSE(alive()) << "the workers outlived their sweep";

  auto again = runCli({"sweep", file.string(), "--jobs", "2", "--out", out.string()});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("0 done already"), std::string::npos) << again.out;
  for (int seed : {1, 2}) {
    const fs::path run = out / "alpha-0.05" / ("seed-" + std::to_string(seed));
    EXPECT_GE(resumedFrom(run), 2000) << seed;
    EXPECT_EQ(csvWithoutWallTime(run), csvWithoutWallTime(soloRun(dir, seed))) << seed;
  }
}

TEST(Sweep, ADirectoryOfAnotherSweepOrInUseIsRefusedAndLeftAsItWas) {
  const fs::path dir = test::freshDir("sweep-dirs");
  const fs::path a = writeFile(dir, "a.sweep.json", chainSweep(30));
  const fs::path b = writeFile(dir, "b.sweep.json", chainSweep(31));
  const fs::path out = dir / "out";
  ASSERT_EQ(runCli({"sweep", a.string(), "--out", out.string()}).code, 0);
  const std::string held = test::readText(out / "sweep.json");
  auto other = runCli({"sweep", b.string(), "--out", out.string()});
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds another sweep ('chain walk', from " + a.string()),
            std::string::npos)
      << other.err;
  EXPECT_EQ(test::readText(out / "sweep.json"), held);
  // A folder with other things in it.
  writeFile(dir / "busy", "notes.txt", "mine");
  auto busy = runCli({"sweep", a.string(), "--out", (dir / "busy").string()});
  EXPECT_EQ(busy.code, 2);
  EXPECT_NE(busy.err.find("is not empty and holds no sweep (it has 'notes.txt')"), std::string::npos);
  // Two sweeps into one directory at once: the second is refused.
  const int lock = open((out / "sweep.lock").c_str(), O_RDWR);
  ASSERT_EQ(flock(lock, LOCK_EX | LOCK_NB), 0);
  auto twice = runCli({"sweep", a.string(), "--out", out.string()});
  close(lock);
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find("another sweep is running in " + out.string()), std::string::npos);
}

TEST(Sweep, AFailingRunIsReportedAndTheOthersRun) {
  const fs::path dir = test::freshDir("sweep-fail");
  // A walk longer than the learner's table: the run fails once the walker leaves the table.
  std::string graph = test::readText(kChain);
  graph.replace(graph.find("\"length\": 11"), 12, "\"length\": 40");
  const fs::path broken = writeFile(dir, "broken.json", graph);
  const fs::path file = writeFile(dir, "mixed.sweep.json", R"({"skygraph_sweep": 1,
    "name": "mixed", "episodes": 50, "seeds": [1, 2],
    "conditions": [{"id": "broken", "graph": ")" + broken.string() + R"("},
                   {"id": "fine", "graph": ")" + kChain + R"("}]})");
  const fs::path out = dir / "out";
  auto r = runCli({"sweep", file.string(), "--jobs", "2", "--out", out.string()});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("run broken seed 1 failed (exit 3: error: episode"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("module 'learner'"), std::string::npos) << r.err;
  for (const char* seed : {"seed-1", "seed-2"}) EXPECT_EQ(episodeReturns(out / "fine" / seed).size(), 50u);
  const Json failures = Json::parse(test::readText(out / "failures.json"));
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_EQ(failures[0]["condition"], "broken");
  auto sum = runCli({"summarize", out.string()});
  EXPECT_EQ(sum.code, 1);
  const std::string md = test::readText(out / "summary" / "summary.md");
  EXPECT_NE(md.find("## Failed runs"), std::string::npos);
  EXPECT_NE(md.find("| fine | 2 of 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| broken | 0 of 2 |"), std::string::npos) << md;
}

TEST(Sweep, SummaryNumbersAreThoseOfTheRunsFiles) {
  const fs::path dir = test::freshDir("sweep-summary");
  const std::string claims = R"(,
  "claims": [
    {"text": "no slip above alpha 0.2", "thesis": "t1", "condition": "noslip", "above": "alpha-0.2", "episodes": [20, 29]},
    {"text": "alpha 0.05 reaches 5", "thesis": "t2", "condition": "alpha-0.05", "at_least": 5, "episodes": [20, 29]}
  ])";
  const fs::path file = writeFile(dir, "chain.sweep.json", chainSweep(30, claims));
  const fs::path out = dir / "out";
  ASSERT_EQ(runCli({"sweep", file.string(), "--out", out.string()}).code, 0);
  auto r = runCli({"summarize", out.string()});
  EXPECT_EQ(r.code, 1) << r.err;  // the second claim cannot hold: a return is at most 1 here
  // Per episode, by hand from the three runs' files.
  std::vector<std::vector<double>> ret(3);
  for (int s = 0; s < 3; ++s) {
    std::ifstream in(out / "noslip" / ("seed-" + std::to_string(s + 1)) / "episodes.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) ret[s].push_back(std::stod(line.substr(line.find(',') + 1)));
  }
  std::ifstream csv(out / "summary" / "noslip.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "episode,mean,std,stderr,ci95_low,ci95_high,count,filtered");
  double filtered = 0;
  const double a = 1 - std::exp(-1.0 / 5);
  for (int e = 0; e < 30; ++e) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<double> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(std::stod(cell));
    const double m = (ret[0][e] + ret[1][e] + ret[2][e]) / 3;
    double ssq = 0;
    for (int s = 0; s < 3; ++s) ssq += (ret[s][e] - m) * (ret[s][e] - m);
    const double sd = std::sqrt(ssq / 2), se = sd / std::sqrt(3.0);
    filtered = e == 0 ? m : filtered + a * (m - filtered);
    EXPECT_EQ(c[0], e);
    EXPECT_NEAR(c[1], m, 1e-12);
    EXPECT_NEAR(c[2], sd, 1e-12);
    EXPECT_NEAR(c[3], se, 1e-12);
    EXPECT_NEAR(c[4], m - 4.303 * se, 1e-9);  // Student's t, 2 degrees of freedom
    EXPECT_NEAR(c[6], 3, 0);
    EXPECT_NEAR(c[7], filtered, 1e-12);
  }
  const Json summary = Json::parse(test::readText(out / "summary" / "summary.json"));
  ASSERT_EQ(summary["claims"].size(), 2u);
  EXPECT_FALSE(summary["claims"][1]["holds"].get<bool>());
  EXPECT_NE(r.out.find("does not hold: alpha 0.05 reaches 5"), std::string::npos) << r.out;
  double window = 0;  // noslip over episodes 20-29, the mean of the seeds' means
  for (int s = 0; s < 3; ++s)
    for (int e = 20; e < 30; ++e) window += ret[s][e] / 30;
  EXPECT_NEAR(summary["conditions"]["noslip"]["windows"][1]["mean"].get<double>(), window, 1e-12);
  EXPECT_NE(test::readText(out / "summary" / "summary.md").find("| noslip | 3 of 3 |"),
            std::string::npos);
  EXPECT_EQ(runCli({"summarize", dir.string()}).code, 2);  // no sweep there
}

// An unstable simulation ends a humanoid episode with a module warning in events.jsonl (the
// thesis has no penalty for it); the summary says how often that happened.
TEST(Sweep, TheSummaryCountsTheRunsWarnings) {
  const fs::path dir = test::freshDir("sweep-warnings");
  const fs::path file = writeFile(dir, "chain.sweep.json", chainSweep(30));
  const fs::path out = dir / "out";
  ASSERT_EQ(runCli({"sweep", file.string(), "--out", out.string()}).code, 0);
  // Two warnings in seed 2 of noslip, written as the graph writes a module's warning.
  {
    std::ofstream events(out / "noslip" / "seed-2" / "events.jsonl", std::ios::app);
    for (int episode : {3, 4})
      events << Json({{"type", "warning"}, {"module", "robot"}, {"episode", episode}, {"step", 7},
                      {"message", "the simulation became unstable at t = 1.5 s"}}).dump()
             << "\n";
  }
  ASSERT_EQ(runCli({"summarize", out.string()}).code, 0);
  const Json summary = Json::parse(test::readText(out / "summary" / "summary.json"));
  EXPECT_EQ(summary["conditions"]["noslip"]["warnings"], 2);
  EXPECT_EQ(summary["conditions"]["noslip"]["runs_warned"], 1);
  EXPECT_EQ(summary["conditions"]["alpha-0.2"]["warnings"], 0);
  const std::string md = test::readText(out / "summary" / "summary.md");
  EXPECT_NE(md.find("- noslip: 2 in 1 of 3 runs; first: seed 2, episode 3, robot: the simulation "
                    "became unstable at t = 1.5 s"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- alpha-0.2: none"), std::string::npos) << md;
}

// The runs each array task leaves in `out`, in the sweep's order (conditions, then seeds).
std::vector<std::string> runsIn(const fs::path& out) {
  std::vector<std::string> found;
  for (const char* cond : {"alpha-0.05", "alpha-0.2", "noslip"})
    for (const char* seed : {"seed-1", "seed-2", "seed-3"})
      if (fs::exists(out / cond / seed / "episodes.csv")) found.push_back(std::string(cond) + "/" + seed);
  return found;
}

std::string arrayTask(const fs::path& script, int k) {
  return "SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " bash " + test::shellQuote(script.string()) +
         " > /dev/null 2>&1";
}

TEST(Sweep, TheSlurmScriptsTasksGiveTheLocalSweepsRuns) {
  const fs::path dir = test::freshDir("sweep-slurm");
  const fs::path file = writeFile(dir, "chain.sweep.json", chainSweep(30, R"(,
  "slurm": {"time": "00:10:00", "memory": "500M", "runs_per_task": 2})"));
  const fs::path out = dir / "cluster";
  auto w = runCli({"sweep", file.string(), "--out", out.string(), "--slurm-script"});
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_NE(w.out.find("5 array tasks of 2 runs"), std::string::npos) << w.out;
  const fs::path script = out / "sweep.sbatch";
  std::string text = test::readText(script);
  // 9 runs, 2 a task: 5 tasks, each asking for two runs' time.
  for (const std::string& line :
       {std::string("#SBATCH --array=0-4\n"), std::string("#SBATCH --time=00:20:00\n"),
        std::string("#SBATCH --mem=500M\n"), "#SBATCH --output=" + out.string() + "/slurm-%A_%a.out\n",
        std::string("9 runs (3 conditions x 3 seeds), 2 per array task (5 tasks)"),
        std::string("--time is the sweep file's time per run (00:10:00) x 2."),
        std::string(" --runs-per-task 2 --task \"${SLURM_ARRAY_TASK_ID")})
    EXPECT_NE(text.find(line), std::string::npos) << line << text;
  EXPECT_EQ(text.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_FALSE(fs::exists(out / "noslip")) << "writing the script runs nothing";
  // Each array task's command in turn, as the array job runs it (tests/cluster/slurm_sweep.sh
  // submits such a script to a Slurm started on this machine); each runs its own runs only.
  const std::vector<std::vector<std::string>> runs_after = {
      {"alpha-0.05/seed-1", "alpha-0.05/seed-2"},
      {"alpha-0.05/seed-1", "alpha-0.05/seed-2", "alpha-0.05/seed-3", "alpha-0.2/seed-1"}};
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(std::system(arrayTask(script, k).c_str()), 0) << "task " << k;
    if (k < 2) {
      EXPECT_EQ(runsIn(out), runs_after[k]) << "after task " << k;
    }
  }
  EXPECT_EQ(runsIn(out).size(), 9u);
  EXPECT_NE(std::system(("bash " + test::shellQuote(script.string()) + " > /dev/null 2>&1").c_str()), 0)
      << "outside an array job the script refuses";
  auto past = runCli({"sweep", file.string(), "--out", out.string(), "--task", "5"});
  EXPECT_EQ(past.code, 2);
  EXPECT_NE(past.err.find("--task 5: the sweep's array tasks are 0-4 (9 runs, 2 per task)"),
            std::string::npos) << past.err;
  const fs::path local = dir / "local";
  ASSERT_EQ(runCli({"sweep", file.string(), "--jobs", "2", "--out", local.string()}).code, 0);
  for (const char* cond : {"alpha-0.05", "alpha-0.2", "noslip"})
    for (const char* seed : {"seed-1", "seed-2", "seed-3"}) {
      EXPECT_EQ(episodeReturns(out / cond / seed).size(), 30u) << cond << seed;
      EXPECT_EQ(csvWithoutWallTime(out / cond / seed), csvWithoutWallTime(local / cond / seed)) << cond << seed;
    }
  EXPECT_EQ(runCli({"summarize", out.string()}).code, 0);

  // --runs-per-task over the file's: 4 a task, the last task holding the one left.
  w = runCli({"sweep", file.string(), "--out", out.string(), "--slurm-script", "--runs-per-task", "4"});
  ASSERT_EQ(w.code, 0) << w.err;
  text = test::readText(script);
  for (const char* line : {"#SBATCH --array=0-2\n", "#SBATCH --time=00:40:00\n", " --runs-per-task 4 --task "})
    EXPECT_NE(text.find(line), std::string::npos) << line << text;
  auto last = runCli({"sweep", file.string(), "--out", out.string(), "--runs-per-task", "4", "--task", "2"});
  EXPECT_EQ(last.code, 0) << last.err;
  EXPECT_NE(last.out.find("1 runs (3 conditions x 3 seeds, 30 episodes each), 1 done already"),
            std::string::npos) << last.out;
  EXPECT_NE(last.out.find("array task 2 of 3: runs 8-8 of 0-8"), std::string::npos) << last.out;
  // More runs a task than the sweep has: one task of all 9, asking for 9 runs' time.
  w = runCli({"sweep", file.string(), "--out", out.string(), "--slurm-script", "--runs-per-task", "200"});
  ASSERT_EQ(w.code, 0) << w.err;
  text = test::readText(script);
  for (const char* line : {"#SBATCH --array=0-0\n", "#SBATCH --time=01:30:00\n"})
    EXPECT_NE(text.find(line), std::string::npos) << line << text;

  for (const auto& [args, expect] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--runs-per-task", "0", "--slurm-script"}, "--runs-per-task needs a whole number from 1 to 100000, not '0'"},
           {{"--runs-per-task", "2"}, "--runs-per-task groups runs into Slurm array tasks"},
           {{"--slurm-script", "--task", "0"}, "not both"}}) {
    std::vector<std::string> all = {"sweep", file.string(), "--out", out.string()};
    all.insert(all.end(), args.begin(), args.end());
    auto r = runCli(all);
    EXPECT_EQ(r.code, 2) << expect;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  }
}

TEST(Sweep, SlurmTimesReadAndWrittenAsSbatchDoes) {
  const std::vector<std::pair<std::string, long>> good = {
      {"90", 5400}, {"5:30", 330}, {"1:02:03", 3723}, {"2-3", 2 * 86400 + 3 * 3600},
      {"1-00:30", 86400 + 1800}, {"1-2:03:04", 86400 + 7384}, {"00:10:00", 600}};
  for (const auto& [text, seconds] : good) {
    long s = 0;
    EXPECT_TRUE(parseSlurmTime(text, s)) << text;
    EXPECT_EQ(s, seconds) << text;
  }
  for (const char* bad : {"", "0", "00:00:00", "1:60", "1:00:60", "1-24", "1-2:60", "a", "1::2",
                          "1:2:3:4", "-1", "1-", "366-0", "INFINITE", "12345678"}) {
    long s = -7;
    EXPECT_FALSE(parseSlurmTime(bad, s)) << bad;
    EXPECT_EQ(s, -7) << bad;
  }
  EXPECT_EQ(formatSlurmTime(600), "00:10:00");
  EXPECT_EQ(formatSlurmTime(23 * 3600 + 59 * 60 + 59), "23:59:59");
  EXPECT_EQ(formatSlurmTime(86400), "1-00:00:00");
  EXPECT_EQ(formatSlurmTime(100 * 86400 + 3723), "100-01:02:03");
}

TEST(Sweep, MpiOptionsAreCheckedAndABuildWithoutMpiSaysHowToGetIt) {
  const fs::path dir = test::freshDir("sweep-mpi-options");
  const fs::path file = writeFile(dir, "chain.sweep.json", chainSweep(5));
  const std::string out = (dir / "out").string();
  for (const auto& [args, expect] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--shared-fs"}, "--shared-fs goes with --mpi"},
           {{"--mpi", "--jobs", "2"}, "--mpi runs one run per MPI rank"},
           {{"--mpi", "--task", "0"}, "--mpi runs one run per MPI rank"},
           {{"--mpi", "--slurm-script"}, "--mpi runs one run per MPI rank"}}) {
    std::vector<std::string> all = {"sweep", file.string(), "--out", out};
    all.insert(all.end(), args.begin(), args.end());
    auto r = runCli(all);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  }
#ifndef SKYGRAPH_BUILT_WITH_MPI
  auto r = runCli({"sweep", file.string(), "--mpi", "--out", out});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("built without MPI"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-DSKYGRAPH_MPI=ON"), std::string::npos) << r.err;
#endif
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, LowPassAndTQuantiles) {
  EXPECT_EQ(lowPass({1, 2, 3}, 0), (std::vector<double>{1, 2, 3}));
  const double a = 1 - std::exp(-0.5);  // time constant 2
  const auto y = lowPass({0, 10, 10}, 2);
  EXPECT_DOUBLE_EQ(y[1], 10 * a);
  EXPECT_DOUBLE_EQ(y[2], 10 * a + a * (10 - 10 * a));
  EXPECT_DOUBLE_EQ(t95(1), 12.706);
  EXPECT_DOUBLE_EQ(t95(9), 2.262);
  EXPECT_DOUBLE_EQ(t95(1000), 1.96);
}

// Learning speed: the first episode from which the curve stays at or above 0.8 of its end.
TEST(Sweep, LearningSpeedIsWhereTheCurveStaysAboveTheFractionOfItsEnd) {
  EXPECT_EQ(learningSpeed({-0.5, 0.9, 0.5, 0.85, 0.95, 1.0}, 0.8), 3)
      << "0.9 at episode 1 does not stay: 0.5 follows; from 3 on all are >= 0.8";
  EXPECT_EQ(learningSpeed({0.9, 0.95, 1.0}, 0.8), 0);
  EXPECT_EQ(learningSpeed({0.5, 0.2, -0.1}, 0.8), 3) << "a run that ends at or below 0 never learned";
  EXPECT_EQ(learningSpeed({}, 0.8), 0);
}

TEST(Sweep, AFasterClaimComparesTheRunsLearningSpeeds) {
  const fs::path dir = test::freshDir("sweep-speed");
  // The chain walk's runs; noslip learns its walk in fewer episodes than slipping ones.
  const std::string speed = R"(,
  "claims": [{"text": "noslip learns faster", "condition": "noslip", "faster_than": "alpha-0.05",
              "thesis": "-"}])";
  std::string text = chainSweep(30, speed);
  text.replace(text.find("\"filter_episodes\": 5}"), 21, "\"filter_episodes\": 5, \"speed\": 0.8}");
  const fs::path file = writeFile(dir, "chain.sweep.json", text);
  const fs::path out = dir / "out";
  ASSERT_EQ(runCli({"sweep", file.string(), "--out", out.string()}).code, 0);
  runCli({"summarize", out.string()});
  const Json summary = Json::parse(test::readText(out / "summary" / "summary.json"));
  for (const char* c : {"noslip", "alpha-0.05", "alpha-0.2"}) {
    const Json& sp = summary["conditions"][c]["speed"];
    ASSERT_TRUE(sp.is_object()) << c;
    EXPECT_EQ(sp["runs"], 3) << c;
    EXPECT_GE(sp["episode"].get<double>(), 0) << c;
    EXPECT_LE(sp["episode"].get<double>(), 30) << c;
    EXPECT_LE(sp["ci95_low"].get<double>(), sp["ci95_high"].get<double>()) << c;
  }
  // The mean curve's speed, recomputed here from the summary's filtered column.
  std::vector<double> filtered;
  std::istringstream csv(test::readText(out / "summary" / "noslip.csv"));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) filtered.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  EXPECT_EQ(summary["conditions"]["noslip"]["speed"]["episode"].get<double>(),
            static_cast<double>(learningSpeed(filtered, 0.8)));
  // The verdict is the comparison of the two conditions' speeds, whichever way it goes.
  const bool faster = summary["conditions"]["noslip"]["speed"]["episode"].get<double>() <
                      summary["conditions"]["alpha-0.05"]["speed"]["episode"].get<double>();
  EXPECT_EQ(summary["claims"][0]["holds"].get<bool>(), faster);
  EXPECT_NE(test::readText(out / "summary" / "summary.md").find("## Learning speed"),
            std::string::npos);

  // The same runs with a revised claim: the sweep takes the file's new claims (nothing to run),
  // and the summary judges them.
  std::string revised = text;
  revised.replace(revised.find("noslip learns faster"), 20, "noslip is quicker!!!");
  writeFile(dir, "chain.sweep.json", revised);
  ASSERT_EQ(runCli({"sweep", file.string(), "--out", out.string()}).code, 0);
  runCli({"summarize", out.string()});
  EXPECT_EQ(Json::parse(test::readText(out / "summary" / "summary.json"))["claims"][0]["text"],
            "noslip is quicker!!!");

  // Refused: a speed claim without "speed", with "episodes", and an unknown summary key.
  Sweep s;
  std::string bad = chainSweep(30, speed);
  Problems p = parseSweep(bad, "bad.sweep.json", dir, s);
  EXPECT_NE(formatProblems(p).find("\"faster_than\" needs \"summary\": {\"speed\": F}"),
            std::string::npos)
      << formatProblems(p);
  bad.replace(bad.find("\"filter_episodes\": 5}"), 21, "\"filter_episodes\": 5, \"filter\": 5}");
  p = parseSweep(bad, "bad.sweep.json", dir, s);
  EXPECT_NE(formatProblems(p).find("unknown key \"filter\""), std::string::npos) << formatProblems(p);
}

}  // namespace
}  // namespace skygraph
