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

}  // namespace skygraph::test
