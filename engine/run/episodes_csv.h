// Reading a run directory's episodes.csv back (written by RunRecorder for `skygraph-run`, sweeps
// and the app): for the app's plots, a sweep's summary and benchmarks alike.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace skygraph {

struct EpisodeRow {
  double episode = 0, ret = 0, steps = 0, actions = 0, sim_time = 0, wall_time = 0;
};

// The rows of RUN_DIR/episodes.csv. Returns an error that names the file and line (a missing
// file: that it is no run directory), or empty.
std::string readEpisodesCsv(const std::filesystem::path& run_dir, std::vector<EpisodeRow>& rows);

// The return column alone, as far as the file reads (empty when it does not).
std::vector<double> episodeReturns(const std::filesystem::path& run_dir);

}  // namespace skygraph
