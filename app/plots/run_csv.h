// Reads a run directory's episodes.csv (written by `skygraph-run` and by the app's recorded
// runs), so that a run done in class, or overnight, can be plotted in the window later.
#pragma once

#include <QString>
#include <vector>

namespace skygraph::app {

struct EpisodeRow {
  double episode = 0, ret = 0, steps = 0, actions = 0, sim_time = 0, wall_time = 0;
};

// The rows of DIR/episodes.csv. Returns an error that names the file and line, or empty.
QString readEpisodesCsv(const QString& dir, std::vector<EpisodeRow>& rows);

}  // namespace skygraph::app
