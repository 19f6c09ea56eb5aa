#include "app/run/probes.h"

#include <chrono>

namespace skygraph::app {

namespace {

bool numeric(const PortBase* p) {
  return p && p->kind() == PortKind::DataOut &&
         (p->type() == typeOf<double>() || p->type() == typeOf<int>());
}

double read(const PortBase* p) {
  if (p->type() == typeOf<double>()) return static_cast<const OutPort<double>*>(p)->get();
  return static_cast<const OutPort<int>*>(p)->get();
}

}  // namespace

bool Probes::add(const Graph& g, const std::string& label) {
  if (!numeric(g.findPort(label))) return false;
  std::lock_guard lock(mutex_);
  for (const auto& l : labels_)
    if (l == label) return true;
  labels_.push_back(label);
  return true;
}

void Probes::clear() {
  std::lock_guard lock(mutex_);
  labels_.clear();
}

std::vector<std::string> Probes::labels() const {
  std::lock_guard lock(mutex_);
  return labels_;
}

std::vector<ProbeSample> Probes::sample(Graph& g, EpisodeLoop& loop) {
  if (&loop != loop_) {
    // A new run: find its clock once, not at every safe point.
    loop_ = &loop;
    episode_port_ = &static_cast<const OutPort<int>*>(loop.port("episode"))->get();
    time_port_ = &static_cast<const OutPort<double>*>(loop.port("time"))->get();
    episode_ = -1;
    elapsed_before_episode_ = last_time_ = 0;
  }
  const long ep = *episode_port_;
  const double t_ep = *time_port_;
  if (ep != episode_) {
    elapsed_before_episode_ += last_time_;
    episode_ = ep;
  }
  last_time_ = t_ep;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (wall - last_sample_wall_ < 0.02) return {};
  last_sample_wall_ = wall;
  std::vector<ProbeSample> out;
  std::lock_guard lock(mutex_);
  for (const auto& l : labels_)
    if (const PortBase* p = g.findPort(l); numeric(p))
      out.push_back({QString::fromStdString(l), elapsed_before_episode_ + t_ep, read(p)});
  return out;
}

}  // namespace skygraph::app
