// libFuzzer target: any bytes as a graph file must give a graph or problems, never a crash,
// a hang or an exception. The engine's own node types are enough to reach every part of the
// loader (params, composites, links, limits).
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/core/core_nodes.h"
#include "engine/file/graph_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const skygraph::NodeRegistry* registry = [] {
    auto* r = new skygraph::NodeRegistry;
    skygraph::registerCoreNodes(*r);
    return r;
  }();
  skygraph::LoadOptions options;
  options.max_modules = 10000;  // the limit itself is tested; a large one only slows the search
  const std::string text(reinterpret_cast<const char*>(data), size);
  const skygraph::LoadResult r =
      skygraph::loadGraphText(text, "fuzz.json", "/nonexistent", *registry, options);
  if (r.ok() == !r.problems.empty()) __builtin_trap();  // a graph xor problems
  (void)skygraph::formatProblems(r.problems);
  return 0;
}
