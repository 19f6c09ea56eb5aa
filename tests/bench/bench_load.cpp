// Graph loading time against the node count: it must grow linearly (the loader once took 26 s
// for 65,536 nodes and over 100 s for 131,072, quadratic in lookups by id).
#include <chrono>
#include <cstdio>
#include <string>

#include "engine/file/graph_file.h"
#include "nodes/register_all.h"
#include "tests/support/graph_texts.h"

namespace {

using skygraph::test::wideGraph;

}  // namespace

int main() {
  skygraph::NodeRegistry registry;
  skygraph::registerAllNodes(registry);
  std::printf("%10s %10s %10s %14s\n", "nodes", "MB", "load s", "us per node");
  for (int n : {16384, 32768, 65536, 131072}) {
    const std::string text = wideGraph(n);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = skygraph::loadGraphText(text, "wide.json", ".", registry);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.ok()) {
      std::fprintf(stderr, "%s", skygraph::formatProblems(r.problems).c_str());
      return 1;
    }
    std::printf("%10d %10.1f %10.2f %14.2f\n", n, text.size() / 1e6, s, s * 1e6 / n);
  }
  return 0;
}
