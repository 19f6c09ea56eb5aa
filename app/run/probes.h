// Probes: numeric out-ports the user picked on the canvas, read on the engine thread at safe
// points (a few times a second at most per port) and handed to the GUI as (time, value) pairs.
#pragma once

#include <QString>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/graph.h"
#include "engine/run/episode_loop.h"

namespace skygraph::app {

struct ProbeSample {
  QString label;
  double time;  // simulated seconds since the run started
  double value;
};

class Probes {
 public:
  // "node.port" of a real or int out-port; false (and nothing added) for anything else.
  bool add(const Graph& g, const std::string& label);
  void clear();
  std::vector<std::string> labels() const;

  // On the engine thread: the values due now, or nothing.
  std::vector<ProbeSample> sample(Graph& g, EpisodeLoop& loop);

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> labels_;
  const EpisodeLoop* loop_ = nullptr;
  const int* episode_port_ = nullptr;
  const double* time_port_ = nullptr;
  double elapsed_before_episode_ = 0;
  long episode_ = -1;
  double last_time_ = 0;
  double last_sample_wall_ = 0;
};

}  // namespace skygraph::app
