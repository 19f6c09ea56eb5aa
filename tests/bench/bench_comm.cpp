// The thesis's modular-communication benchmark (section 3.4, figure 3.2, table 3.1):
// the same work as a plain C++ class, as a module called directly ("No com"), and as MTest +
// MRepeater modules loaded from graphs/bench/comm.json and run through real ports.
//   bench_comm [--reps R] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "engine/file/graph_file.h"
#include "engine/run/episode_loop.h"
#include "nodes/register_all.h"
#include "nodes/util/mtest.h"

namespace {

using namespace skygraph;

// Figure 3.2, with N1 and N2 read at run time so the compiler cannot fold the loops away.
class TTest {
 public:
  explicit TTest(int n2) : n2_(n2) {}
  void Init() { a_ = 1; }
  void Step() {
    for (int i = 0; i < n2_; ++i) a_ += (a_ % 10 == 0) ? 2 : 1;
  }
  int a() const { return a_; }

 private:
  int n2_;
  int a_ = 0;
};

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Row {
  long n1, n2;
  double cpp_s, nocom_s, graph_s;
};

}  // namespace

int main(int argc, char** argv) {
  int reps = 5;
  std::string json_file;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      json_file = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_comm [--reps R] [--json FILE]\n");
      return 2;
    }
  }
  NodeRegistry registry;
  registerAllNodes(registry);
  const std::string graph_file = std::string(SKYGRAPH_SOURCE_DIR) + "/graphs/bench/comm.json";

  const long sizes[][2] = {{100000000, 1}, {10000000, 10}, {1000000, 100}, {100000, 1000}};
  std::vector<Row> rows;
  long checksum = 0;
  for (const auto& sz : sizes) {
    const long n1 = sz[0], n2 = sz[1];
    std::vector<double> cpp, nocom, graph;
    for (int r = 0; r < reps; ++r) {
      {
        auto t0 = std::chrono::steady_clock::now();
        TTest test(static_cast<int>(n2));
        test.Init();
        for (long i = 0; i < n1; ++i) test.Step();
        cpp.push_back(seconds(t0));
        checksum += test.a();
      }
      {
        auto m = registry.create("MTest");
        auto& mt = static_cast<MTest&>(*m);
        mt.n2.set(n2);
        mt.reset();
        auto t0 = std::chrono::steady_clock::now();
        for (long i = 0; i < n1; ++i) mt.onStep();
        nocom.push_back(seconds(t0));
        checksum += mt.a.get();
      }
      {
        LoadOptions lo;
        lo.sets = {{"n1", std::to_string(n1)}, {"n2", std::to_string(n2)}};
        LoadResult loaded = loadGraphFile(graph_file, registry, lo);
        if (!loaded.ok()) {
          std::fprintf(stderr, "%s", formatProblems(loaded.problems).c_str());
          return 2;
        }
        Graph& g = *loaded.graph;
        for (const auto& m : g.modules()) m->reset();
        auto* loop = static_cast<EpisodeLoop*>(g.find("loop"));
        auto* a = static_cast<OutPort<int>*>(g.findPort("test.a"));
        auto t0 = std::chrono::steady_clock::now();
        loop->runEpisode(0);
        graph.push_back(seconds(t0));
        checksum += a->get();
      }
    }
    rows.push_back({n1, n2, median(cpp), median(nocom), median(graph)});
  }

  std::printf("Modular communication (thesis table 3.1), median of %d runs, seconds\n", reps);
  std::printf("%10s %6s %10s %10s %10s %8s\n", "N1", "N2", "C++ class", "No com", "SkyGraph",
              "ratio");
  for (const Row& r : rows)
    std::printf("%10ld %6ld %10.3f %10.3f %10.3f %8.3f\n", r.n1, r.n2, r.cpp_s, r.nocom_s,
                r.graph_s, r.graph_s / r.cpp_s);
  // The work's result, printed as figure 3.2 prints it, so that no loop is optimized away.
  std::printf("checksum %ld\n", checksum);

  if (!json_file.empty()) {
    Json out = {{"rows", Json::array()}};
    for (const Row& r : rows)
      out["rows"].push_back({{"n1", r.n1}, {"n2", r.n2}, {"cpp_s", r.cpp_s},
                             {"nocom_s", r.nocom_s}, {"graph_s", r.graph_s}});
    std::ofstream(json_file) << out.dump(2) << "\n";
  }
  return 0;
}
