// The registry every test uses: all node types of the build.
#pragma once

#include <filesystem>
#include <string>

#include "engine/core/registry.h"
#include "nodes/register_all.h"

namespace skygraph::test {

inline const NodeRegistry& registry() {
  static const NodeRegistry r = [] {
    NodeRegistry reg;
    registerAllNodes(reg);
    return reg;
  }();
  return r;
}

inline std::filesystem::path sourceDir() { return SKYGRAPH_SOURCE_DIR; }

// A fresh, empty folder under the system's temporary directory.
inline std::filesystem::path freshDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("skygraph-test-" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace skygraph::test
