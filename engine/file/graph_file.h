// Graph file format v1 (JSON): reading, checking and building a runnable Graph.
//
//   {"skygraph": 1, "name": ..., "description": ...,
//    "params": {"alpha": 0.3, "layout": {"value": 0, "help": "..."}},
//    "nodes": [{"id": "q", "type": "TabularQ", "params": {"alpha": "$alpha"}}],
//    "links": [{"from": "loop.control_step", "to": "q.step"}],
//    "composites": {"Agent": {...definition...}, "Other": "lib/agents.json"},
//    "run": {"episodes": 100, "seed": 1},
//    "ui": {...layout, ignored headless...}}
//
// Every problem is reported at once with its place; a graph with any problem is not built.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/graph.h"
#include "engine/file/problems.h"

namespace skygraph {

constexpr int kGraphFormatVersion = 1;

struct LoadOptions {
  std::vector<std::pair<std::string, std::string>> sets;  // --set NAME=VALUE
  std::uint64_t seed = 1;
  int max_library_depth = 8;   // library files that name further libraries
  int max_composite_depth = 32;
  // Nodes instantiated in all, composites flattened: composites that each instantiate the next
  // twice would otherwise make 2^depth modules from a file of a few lines.
  long max_modules = 1000000;
  JsonLimits limits;
};

struct LoadResult {
  std::unique_ptr<Graph> graph;  // null when there are problems
  Problems problems;
  // The graph as run: --set values applied, library composites copied in, so that a run
  // directory holds all it needs.
  Json frozen;
  std::string name;
  std::string description;
  long default_episodes = 100;
  std::uint64_t default_seed = 1;

  bool ok() const { return graph != nullptr; }
};

LoadResult loadGraphFile(const std::filesystem::path& file, const NodeRegistry& registry,
                         const LoadOptions& options = {});
// `label` names the text in messages; libraries are looked up relative to `dir`.
LoadResult loadGraphText(const std::string& text, const std::string& label,
                         const std::filesystem::path& dir, const NodeRegistry& registry,
                         const LoadOptions& options = {});

// Reads a graph or library file within the size limit; returns an error text, or empty.
std::string readGraphSource(const std::filesystem::path& path, const JsonLimits& limits,
                            std::string& text);

// Brings an older format's document up to kGraphFormatVersion; each step is one function.
// Returns false (and says why) for a version this build cannot read.
bool migrateGraphDocument(Json& doc, int version, std::string& why);

}  // namespace skygraph
