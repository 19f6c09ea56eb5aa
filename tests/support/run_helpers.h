// Running graphs from tests: in-process through the runner, and reading what a run wrote.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/run/episodes_csv.h"
#include "engine/run/runner.h"
#include "tests/support/test_registry.h"

namespace skygraph::test {

// The tutorial chain walk, the smallest graph that runs: the run-directory tests use it.
inline const std::filesystem::path kChain = sourceDir() / "graphs/tutorial/chain_walk.json";

inline RunOptions chainRun(const std::filesystem::path& out, long episodes,
                           std::uint64_t seed = 1) {
  RunOptions o;
  o.graph_file = kChain;
  o.out_dir = out;
  o.episodes = episodes;
  o.seed = seed;
  return o;
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// episodes.csv without its last column (wall_time), the part that must repeat bit for bit.
inline std::string csvWithoutWallTime(const std::filesystem::path& run_dir) {
  std::istringstream in(readText(run_dir / "episodes.csv"));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

inline double mean(const std::vector<double>& v, size_t from, size_t to) {
  double s = 0;
  for (size_t i = from; i < to; ++i) s += v[i];
  return s / static_cast<double>(to - from);
}

struct RunOutput {
  int code = -1;
  std::string out;
  std::string err;
};

inline RunOutput runGraph(RunOptions o) {
  std::ostringstream out, err;
  RunOutput r;
  r.code = startRun(o, registry(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

inline RunOutput resume(const std::filesystem::path& dir, std::optional<long> episodes) {
  std::ostringstream out, err;
  RunOutput r;
  r.code = resumeRun(dir, episodes, false, registry(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// `o` run for `episodes` at once (in `whole`), and for `cut` episodes then resumed to `episodes`
// (in `parts`): a resumed run must equal the uninterrupted one. `error` holds the first failing
// step's stderr.
struct WholeAndResumed {
  std::filesystem::path whole, parts;
  std::string error;
};

inline WholeAndResumed runWholeAndResumed(RunOptions o, long episodes, long cut,
                                          const std::string& name) {
  WholeAndResumed w{freshDir(name + "-whole"), freshDir(name + "-parts"), {}};
  o.episodes = episodes;
  o.out_dir = w.whole;
  if (auto a = runGraph(o); a.code != kExitOk) {
    w.error = "whole run: " + a.err;
    return w;
  }
  o.episodes = cut;
  o.out_dir = w.parts;
  if (auto b = runGraph(o); b.code != kExitOk) {
    w.error = "first part: " + b.err;
    return w;
  }
  if (auto c = resume(w.parts, episodes); c.code != kExitOk) w.error = "resume: " + c.err;
  return w;
}

}  // namespace skygraph::test
