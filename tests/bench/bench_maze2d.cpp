// Episodes per second of the shipped Maze2D graphs, headless, through the real runner with its
// logging (episodes.csv, events.jsonl, a closing checkpoint) into a temporary run directory.
//   bench_maze2d [--episodes N] [--json FILE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/run/runner.h"
#include "nodes/register_all.h"

int main(int argc, char** argv) {
  using namespace skygraph;
  namespace fs = std::filesystem;
  long episodes = 1000;
  std::string json_file;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--episodes") && i + 1 < argc)
      episodes = std::max(1L, std::atol(argv[++i]));
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
      json_file = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_maze2d [--episodes N] [--json FILE]\n");
      return 2;
    }
  }
  NodeRegistry registry;
  registerAllNodes(registry);
  struct Case {
    const char* name;
    const char* file;
    std::vector<std::pair<std::string, std::string>> sets;
  };
  const std::vector<Case> cases = {
      {"dcob", "dcob.json", {}},
      {"wf_dcob", "wf_dcob.json", {}},
      {"radial16", "radial.json", {{"directions", "16"}}},
      {"radial64", "radial.json", {{"directions", "64"}}},
      {"wf_radial16", "wf_radial.json", {{"directions", "16"}}},
      {"wf_radial64", "wf_radial.json", {{"directions", "64"}}},
  };
  const fs::path tmp = fs::temp_directory_path() / "skygraph-bench-maze2d";
  Json out = {{"graphs", Json::array()}};
  std::printf("Maze2D, layout 0, 12 s limit, %ld episodes, seed 1, logging on\n", episodes);
  std::printf("%-12s %12s %14s %12s\n", "graph", "episodes/s", "steps/episode", "us/action");
  for (const Case& c : cases) {
    fs::remove_all(tmp);
    RunOptions o;
    o.graph_file = fs::path(SKYGRAPH_SOURCE_DIR) / "graphs/maze2d" / c.file;
    o.episodes = episodes;
    o.seed = 1;
    o.out_dir = tmp;
    o.sets = c.sets;
    std::ostringstream sink, err;
    const auto t0 = std::chrono::steady_clock::now();
    const int code = startRun(o, registry, sink, err);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (code != kExitOk) {
      std::fprintf(stderr, "%s: %s", c.name, err.str().c_str());
      return 3;
    }
    // Steps and actions from what the run logged.
    std::ifstream csv(tmp / "episodes.csv");
    std::string line;
    std::getline(csv, line);
    double steps = 0, actions = 0;
    while (std::getline(csv, line)) {
      std::istringstream row(line);
      std::string f[4];
      for (auto& x : f) std::getline(row, x, ',');
      steps += std::stod(f[2]);
      actions += std::stod(f[3]);
    }
    const double eps = static_cast<double>(episodes) / s;
    std::printf("%-12s %12.0f %14.0f %12.2f\n", c.name, eps, steps / episodes, 1e6 * s / actions);
    out["graphs"].push_back({{"graph", c.name}, {"episodes_per_s", eps},
                             {"steps_per_episode", steps / episodes},
                             {"us_per_action", 1e6 * s / actions}});
  }
  fs::remove_all(tmp);
  if (!json_file.empty()) std::ofstream(json_file) << out.dump(2) << "\n";
  return 0;
}
