#include "nodes/rl/fitted_q.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>

namespace skygraph::rl {

SampleMemory::SampleMemory(int memory_episodes, long max_samples)
    : memory_episodes_(memory_episodes), max_samples_(max_samples) {
  if (memory_episodes < 1)
    throw std::invalid_argument("an FQI sample memory holds at least 1 episode, not " +
                                std::to_string(memory_episodes));
  if (max_samples < 1)
    throw std::invalid_argument("an FQI sample memory holds at least 1 four-tuple, not " +
                                std::to_string(max_samples));
}

FourTuple SampleMemory::takeSpare() {
  if (spare_.empty()) return {};
  FourTuple t = std::move(spare_.back());
  spare_.pop_back();
  return t;
}

void SampleMemory::dropLowest() {
  SampleEpisode& e = episodes_.back();
  stored_ -= static_cast<long>(e.samples.size());
  spare_.insert(spare_.end(), std::make_move_iterator(e.samples.begin()),
                std::make_move_iterator(e.samples.end()));
  episodes_.pop_back();
}

bool SampleMemory::add(const Eigen::VectorXd& phi, int action, const Eigen::VectorXd* u,
                       double reward, const Eigen::VectorXd* phi_next) {
  while (sampleCount() >= max_samples_ && !episodes_.empty()) dropLowest();
  if (sampleCount() >= max_samples_) return false;
  FourTuple t = takeSpare();
  t.phi = phi;  // a reused four-tuple has the size already: no allocation
  t.action = action;
  if (u)
    t.u = *u;
  else
    t.u.resize(0);
  t.reward = reward;
  t.terminal = phi_next == nullptr;
  if (phi_next) t.phi_next = *phi_next;
  running_.samples.push_back(std::move(t));
  return true;
}

void SampleMemory::endEpisode(double total_return) {
  running_.total_return = total_return;
  // Before the first of lower or equal return: the newer of equal returns ranks first and so
  // is dropped last.
  auto at = std::find_if(episodes_.begin(), episodes_.end(),
                         [&](const SampleEpisode& e) { return e.total_return <= total_return; });
  stored_ += static_cast<long>(running_.samples.size());
  episodes_.insert(at, std::move(running_));
  running_ = SampleEpisode{};
  while (static_cast<int>(episodes_.size()) > memory_episodes_) dropLowest();
}

void SampleMemory::restore(std::vector<SampleEpisode> episodes, SampleEpisode running) {
  if (static_cast<long>(episodes.size()) > memory_episodes_)
    throw std::invalid_argument(std::to_string(episodes.size()) +
                                " episodes, more than memory_episodes " +
                                std::to_string(memory_episodes_));
  long stored = 0;
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    if (i > 0 && episodes[i].total_return > episodes[i - 1].total_return)
      throw std::invalid_argument("episode " + std::to_string(i) +
                                  " has a higher return than the one ranked before it");
    stored += static_cast<long>(episodes[i].samples.size());
  }
  if (stored + static_cast<long>(running.samples.size()) > max_samples_)
    throw std::invalid_argument(std::to_string(stored + running.samples.size()) +
                                " four-tuples, more than max_samples " +
                                std::to_string(max_samples_));
  episodes_ = std::move(episodes);
  running_ = std::move(running);
  stored_ = stored;
  spare_.clear();
}

FittedQ::FittedQ(fa::ActionValueFunction& q, FQIConfig config) : q_(q), config_(config) {
  if (!(config.gamma >= 0 && config.gamma <= 1))
    throw std::invalid_argument("FQI: gamma must lie in [0, 1]");
  if (!(config.alpha >= 0 && config.alpha <= 1))
    throw std::invalid_argument("FQI: alpha must lie in [0, 1]");
  if (config.n_smp < 1) throw std::invalid_argument("FQI: N_smp must be at least 1");
  if (config.passes < 1) throw std::invalid_argument("FQI: passes must be at least 1");
}

FQIResult FittedQ::iterate(const SampleMemory& memory) {
  const auto& episodes = memory.episodes();
  const std::size_t top = std::min<std::size_t>(episodes.size(), config_.n_smp);
  auto ref = [](const FourTuple& t) {
    return fa::ActionRef{t.action, t.u.size() > 0 ? &t.u : nullptr};
  };
  FQIResult result;
  targets_.clear();
  // Eq. 2.3 with Q_{N-1} frozen: every target before the first parameter changes.
  for (std::size_t e = 0; e < top; ++e)
    for (const FourTuple& t : episodes[e].samples) {
      const double o = t.reward + (t.terminal ? 0.0 : config_.gamma * q_.maxValue(t.phi_next));
      const double error = o - q_.value(t.phi, ref(t));
      result.mean_squared_error += error * error;
      targets_.push_back(o);
    }
  result.samples = static_cast<long>(targets_.size());
  if (result.samples == 0) return result;
  result.mean_squared_error /= static_cast<double>(result.samples);

  Eigen::VectorXd& theta = q_.parameters();
  for (int pass = 0; pass < config_.passes; ++pass) {
    std::size_t n = 0;
    for (std::size_t e = 0; e < top; ++e)
      for (const FourTuple& t : episodes[e].samples) {
        // Gradient descent on (o_n - Q(i_n))^2 / 2.
        const double step = config_.alpha * (targets_[n++] - q_.value(t.phi, ref(t)));
        if (q_.isLinear()) {
          // A linear Q's gradient does not depend on theta: add it in place.
          q_.addGradient(t.phi, ref(t), step, theta);
        } else {
          gradient_.setZero(theta.size());
          q_.addGradient(t.phi, ref(t), 1.0, gradient_);
          theta.noalias() += step * gradient_;
        }
        q_.afterUpdate();
      }
  }
  return result;
}

}  // namespace skygraph::rl
