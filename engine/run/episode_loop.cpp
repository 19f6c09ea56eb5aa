#include "engine/run/episode_loop.h"

#include "engine/core/graph.h"

namespace skygraph {

std::vector<ConfigProblem> EpisodeLoop::configure() {
  if (max_time() == 0 && max_steps() == 0)
    return {{"max_steps",
             "max_time and max_steps are both 0: an episode that no module ends would never end"}};
  return {};
}

EpisodeResult EpisodeLoop::runEpisode(long ep) {
  Graph* g = graph();
  episode_ = static_cast<int>(ep);
  time_ = 0;
  return_ = 0;
  actions_ = 0;
  end_reason_.clear();
  long& steps = steps_;
  steps = 0;
  const double h = dt();
  g->setClock(ep, 0);
  // Before anyone starts the episode: where LS fusion puts the behavior that will run it.
  episode_prepare.emit({ep});
  g->applyPending(this);
  episode_start.emit({ep});
  g->applyPending(this);
  // The reset state is a safe point too: a viewer shows the episode from its first pose.
  if (hook_) hook_();
  while (end_reason_.empty()) {
    control_step.emit({ep, steps, time_, h});
    ++steps;
    // From the count, not by summing dt, so that time does not drift over long episodes.
    time_ = static_cast<double>(steps) * h;
    g->setClock(ep, steps);
    if (g->hasPending()) g->applyPending(this);
    if (hook_) hook_();
    if (!end_reason_.empty()) break;
    if (max_time() > 0 && time_ >= max_time() - 1e-9 * h) end_reason_ = "max_time";
    if (max_steps() > 0 && steps >= max_steps()) end_reason_ = "max_steps";
    if (stop_.load(std::memory_order_relaxed)) end_reason_ = "stopped";
  }
  EpisodeResult r{ep, return_, steps, actions_, time_, end_reason_};
  // An episode cut short is no episode: no module may learn from its end, and it is run again.
  if (end_reason_ == "stopped") return r;
  episode_end.emit(r);
  g->applyPending(this);
  return r;
}

}  // namespace skygraph
