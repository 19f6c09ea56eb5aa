#include "nodes/rl/tabular_q.h"

#include <cmath>

namespace skygraph {

std::vector<ConfigProblem> TabularQ::configure() {
  if (static_cast<long>(states()) * actions() > 50'000'000L)
    return {{"states", "states x actions is too large for a table"}};
  return {};
}

void TabularQ::reset() {
  q_ = Eigen::MatrixXd::Constant(states(), actions(), initial_q());
  prev_state_ = prev_action_ = -1;
  reward_sum_ = 0;
  episodes_ = 0;
}

int TabularQ::readState() {
  const int s = state.get();
  if (s < 0 || s >= states())
    fail("state " + std::to_string(s) + " is outside 0.." + std::to_string(states() - 1));
  return s;
}

int TabularQ::greedy(int s) {
  // Ties broken at random, so that an untrained table does not always pick action 0.
  double best = q_(s, 0);
  int chosen = 0, ties = 1;
  for (int a = 1; a < actions(); ++a) {
    const double v = q_(s, a);
    if (v > best) {
      best = v;
      chosen = a;
      ties = 1;
    } else if (v == best && rng().uniformInt(++ties) == 0) {
      chosen = a;
    }
  }
  return chosen;
}

void TabularQ::update(double target) {
  double& qa = q_(prev_state_, prev_action_);
  qa += alpha() * (target - qa);
  if (!std::isfinite(qa)) fail("Q(" + std::to_string(prev_state_) + ", " +
                               std::to_string(prev_action_) + ") diverged to " + std::to_string(qa));
}

void TabularQ::onStep(const StepInfo&) {
  const int s = readState();
  if (prev_action_ >= 0) update(reward_sum_ + gamma() * q_.row(s).maxCoeff());
  const double eps = epsilon() * std::exp(-epsilon_decay() * static_cast<double>(episodes_));
  const int a = rng().uniform() < eps ? rng().uniformInt(actions()) : greedy(s);
  prev_state_ = s;
  prev_action_ = a;
  reward_sum_ = 0;
  action.emit({a});
}

void TabularQ::onEpisodeEnd(const EpisodeResult& result) {
  if (prev_action_ >= 0) {
    const bool terminal = !isTruncation(result.end_reason);
    update(reward_sum_ + (terminal ? 0.0 : gamma() * q_.row(readState()).maxCoeff()));
  }
  prev_state_ = prev_action_ = -1;
  reward_sum_ = 0;
  ++episodes_;
}

void TabularQ::saveState(Json& s) const {
  s["q"] = toJson(q_);
  s["episodes"] = episodes_;
}

void TabularQ::loadState(const Json& s) {
  if (auto err = fromJson(s.at("q"), q_)) fail("checkpoint: " + *err);
  episodes_ = s.at("episodes").get<long>();
  prev_state_ = prev_action_ = -1;
  reward_sum_ = 0;
}

}  // namespace skygraph
