// The shipped graph files, as the tests that run or open every one of them list them: each
// .json under graphs/ but the libraries of composites (lib/), BF files (bfs/), sweep files
// (sweeps/), model files (models/) and reward-source files (sources/), which are no graphs.
// Sorted.
#pragma once

#include <algorithm>
#include <filesystem>
#include <vector>

namespace skygraph::test {

inline std::vector<std::filesystem::path> shippedGraphFiles() {
  std::vector<std::filesystem::path> files;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::filesystem::path(SKYGRAPH_SOURCE_DIR) / "graphs")) {
    const std::string folder = e.path().parent_path().filename().string();
    if (e.path().extension() == ".json" && folder != "lib" && folder != "bfs" && folder != "sweeps" &&
        folder != "models" && folder != "sources")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace skygraph::test
