// Learning curves of a graph over many seeds: the mean return per window of episodes.
//   learning_curves GRAPH [--seeds N] [--episodes E] [--windows 0-99,100-199,...]
//                   [--set NAME=VALUE ...] [--jobs J] [--csv FILE]
// --csv writes every return as seed,episode,return (for bounds of the learning tests).
// Seeds 1..N run in-process, J at a time, without writing run directories.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "nodes/register_all.h"

namespace {

using namespace skygraph;

struct Window {
  long from, to;  // inclusive
};

std::vector<Window> parseWindows(const std::string& s) {
  std::vector<Window> w;
  size_t pos = 0;
  while (pos < s.size()) {
    const size_t comma = s.find(',', pos);
    const std::string part = s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const size_t dash = part.find('-');
    if (dash == std::string::npos) return {};
    w.push_back({std::atol(part.substr(0, dash).c_str()), std::atol(part.substr(dash + 1).c_str())});
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: learning_curves GRAPH [--seeds N] [--episodes E] [--windows a-b,...] "
                 "[--set NAME=VALUE ...] [--jobs J] [--csv FILE]\n");
    return 2;
  }
  const std::string file = argv[1];
  int seeds = 25, jobs = 2;
  long episodes = 1000;
  std::string windows_text = "0-99,100-199,200-299,900-999";
  std::string csv_path;
  std::vector<std::pair<std::string, std::string>> sets;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string o = argv[i], v = argv[i + 1];
    if (o == "--seeds") seeds = std::max(1, std::atoi(v.c_str()));
    else if (o == "--episodes") episodes = std::max(1L, std::atol(v.c_str()));
    else if (o == "--windows") windows_text = v;
    else if (o == "--jobs") jobs = std::max(1, std::atoi(v.c_str()));
    else if (o == "--csv") csv_path = v;
    else if (o == "--set" && v.find('=') != std::string::npos)
      sets.emplace_back(v.substr(0, v.find('=')), v.substr(v.find('=') + 1));
    else {
      std::fprintf(stderr, "learning_curves: bad option %s\n", o.c_str());
      return 2;
    }
  }
  const std::vector<Window> windows = parseWindows(windows_text);
  if (windows.empty()) {
    std::fprintf(stderr, "learning_curves: --windows needs a-b,c-d,...\n");
    return 2;
  }
  NodeRegistry registry;
  registerAllNodes(registry);

  std::vector<std::vector<double>> returns(static_cast<size_t>(seeds));
  std::vector<std::string> errors;
  std::mutex mutex;
  int next = 0;
  auto worker = [&] {
    for (;;) {
      int s;
      {
        std::lock_guard lock(mutex);
        if (next >= seeds) return;
        s = next++;
      }
      LoadOptions lo;
      lo.sets = sets;
      lo.seed = static_cast<std::uint64_t>(s + 1);
      LoadResult r = loadGraphFile(file, registry, lo);
      if (!r.ok()) {
        std::lock_guard lock(mutex);
        errors.push_back(formatProblems(r.problems));
        return;
      }
      EpisodeLoop* loop = nullptr;
      for (const auto& m : r.graph->modules())
        if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
      try {
        r.graph->resetAll();
        auto& out = returns[static_cast<size_t>(s)];
        for (long e = 0; e < episodes; ++e) out.push_back(loop->runEpisode(e).total_return);
      } catch (const RunFailure& f) {
        std::lock_guard lock(mutex);
        errors.push_back("seed " + std::to_string(s + 1) + ": " + f.moduleId() + ": " + f.what());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!errors.empty()) {
    for (const auto& e : errors) std::fprintf(stderr, "%s\n", e.c_str());
    return 3;
  }

  if (!csv_path.empty()) {
    std::FILE* f = std::fopen(csv_path.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "learning_curves: cannot write %s\n", csv_path.c_str());
      return 3;
    }
    std::fprintf(f, "seed,episode,return\n");
    for (size_t s = 0; s < returns.size(); ++s)
      for (size_t e = 0; e < returns[s].size(); ++e)
        std::fprintf(f, "%zu,%zu,%.17g\n", s + 1, e, returns[s][e]);
    std::fclose(f);
  }

  std::string set_text;
  for (const auto& [k, v] : sets) set_text += " " + k + "=" + v;
  std::printf("%s%s: mean return over %d seeds\n", file.c_str(), set_text.c_str(), seeds);
  for (const Window& w : windows) {
    double sum = 0;
    long n = 0;
    for (const auto& r : returns)
      for (long e = w.from; e <= w.to && e < static_cast<long>(r.size()); ++e, ++n) sum += r[static_cast<size_t>(e)];
    std::printf("  episodes %4ld-%-4ld  %7.3f\n", w.from, w.to, n ? sum / static_cast<double>(n) : 0.0);
  }
  // The first 50-episode window whose mean over seeds exceeds 0.9, as the anchors quote.
  long first = -1;
  for (long start = 0; start + 50 <= episodes && first < 0; start += 50) {
    double sum = 0;
    for (const auto& r : returns)
      for (long e = start; e < start + 50; ++e) sum += r[static_cast<size_t>(e)];
    if (sum / (50.0 * seeds) > 0.9) first = start;
  }
  if (first >= 0)
    std::printf("  first 50-episode window above 0.9: %ld-%ld\n", first, first + 49);
  else
    std::printf("  no 50-episode window above 0.9\n");
  return 0;
}
