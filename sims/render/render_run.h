// `skygraph-run render`: runs a graph headless and draws the last episode (or each listed one) as
// PNG frames and a contact sheet (frames in a row with their times, like the thesis's figures
// 4.13 and 4.14). Runs repeat exactly for a seed, so episode K drawn here is episode K of
// `skygraph-run run` with the same graph, seed and settings.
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
  long episodes = 1;       // episodes run; the last one is drawn unless `draw` lists others
  std::vector<long> draw;  // episodes (0-based, < episodes) to draw; several go to DIR/episode-K
  double fps = 10;
  std::filesystem::path frames_dir = "frames";
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, std::string>> sets;
  int width = 640;
  int height = 480;
  int sheet_frames = 8;  // frames on the contact sheet, evenly spaced over the episode
  // When >= 0: the sheet shows consecutive frames from this simulated time on (the thesis's
  // "snapshots taken in 3-FPS"), instead of frames spread over the whole episode.
  double sheet_from = -1;
};

// Exit codes as skygraph-run's: 0 done, 2 bad input, 3 failure while running.
int renderRun(const RenderOptions& options, const NodeRegistry& registry, std::ostream& out,
              std::ostream& err);

}  // namespace skygraph::render
