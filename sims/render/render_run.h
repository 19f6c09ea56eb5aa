// `skygraph-run render`: runs a graph headless and draws the last episode as PNG frames and a
// contact sheet (frames in a row with their times, like the thesis's figures 4.13 and 4.14).
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/registry.h"

namespace skygraph::render {

struct RenderOptions {
  std::filesystem::path graph_file;
  long episodes = 1;  // the last one is drawn
  double fps = 10;
  std::filesystem::path frames_dir = "frames";
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, std::string>> sets;
  int width = 640;
  int height = 480;
  int sheet_frames = 8;  // frames on the contact sheet, evenly spaced over the episode
};

// Exit codes as skygraph-run's: 0 done, 2 bad input, 3 failure while running.
int renderRun(const RenderOptions& options, const NodeRegistry& registry, std::ostream& out,
              std::ostream& err);

}  // namespace skygraph::render
