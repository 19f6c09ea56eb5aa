#include "nodes/rl/fitted_q_node.h"

#include <cmath>
#include <stdexcept>

namespace skygraph {

std::vector<ConfigProblem> FittedQIterationNode::configure() {
  std::vector<ConfigProblem> problems;
  if (memory_episodes() < n_smp())
    problems.push_back({"memory_episodes", "an FQI sample memory too small for N_smp episodes: " +
                                               std::to_string(memory_episodes()) + " < n_smp " +
                                               std::to_string(n_smp())});
  return problems;
}

void FittedQIterationNode::reset() {
  q_ = avf.get();
  if (!q_) fail("the approximator is not ready");
  rl::FQIConfig c;
  c.gamma = gamma();
  c.alpha = alpha();
  c.n_smp = n_smp();
  c.passes = passes();
  try {
    fqi_ = std::make_unique<rl::FittedQ>(*q_, c);
    memory_ = std::make_unique<rl::SampleMemory>(memory_episodes(), max_samples());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  episodes_ = 0;
  samples_ = iterations_ = 0;
  fit_error_ = 0;
  full_warned_ = false;
}

void FittedQIterationNode::onTransition(const model::Transition& t) {
  if (!t.phi || (!t.terminal && !t.phi_next))
    fail("a transition without phi(x_n) or phi(x_{n+1}): link a QLambda learner's `transition`");
  if (t.phi->size() != q_->featureSize())
    fail("the transition's phi has " + std::to_string(t.phi->size()) +
         " elements; the approximator expects " + std::to_string(q_->featureSize()));
  if (q_->actionDimension() > 0 && !t.u)
    fail("the approximator's actions are continuous, but the transition carries no u");
  const bool kept = memory_->add(*t.phi, t.action, q_->actionDimension() > 0 ? t.u : nullptr,
                                 t.reward, t.terminal ? nullptr : t.phi_next);
  if (!kept && !full_warned_) {
    warn("the FQI sample memory is full (max_samples " + std::to_string(max_samples()) +
         "): the rest of this episode is not kept");
    full_warned_ = true;
  }
  samples_ = static_cast<int>(memory_->sampleCount());
}

void FittedQIterationNode::onEpisodeEnd(const EpisodeResult& result) {
  memory_->endEpisode(result.total_return);
  ++episodes_;
  full_warned_ = false;
  if (episodes_ % n_fqi() == 0) {
    try {
      fit_error_ = fqi_->iterate(*memory_).mean_squared_error;
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    ++iterations_;
    if (!std::isfinite(fit_error_))
      fail("Q diverged: the FQI fit error is " + formatNumber(fit_error_) + " at iteration " +
           std::to_string(iterations_));
  }
  samples_ = static_cast<int>(memory_->sampleCount());
}

namespace {

Json episodeToJson(const rl::SampleEpisode& e) {
  Json samples = Json::array();
  for (const rl::FourTuple& t : e.samples) {
    Json j = {{"phi", toJson(t.phi)}, {"a", t.action}, {"r", t.reward}, {"terminal", t.terminal}};
    if (t.u.size() > 0) j["u"] = toJson(t.u);
    if (!t.terminal) j["phi_next"] = toJson(t.phi_next);
    samples.push_back(std::move(j));
  }
  return {{"return", e.total_return}, {"samples", std::move(samples)}};
}

// Throws std::invalid_argument naming the element that is wrong.
rl::SampleEpisode episodeFromJson(const Json& j, Eigen::Index features, bool continuous,
                                  const std::string& where) {
  auto check = [&](const std::optional<std::string>& e, const std::string& what) {
    if (e) throw std::invalid_argument(where + what + ": " + *e);
  };
  if (!j.is_object() || !j.contains("return") || !j.contains("samples") ||
      !j.at("samples").is_array())
    throw std::invalid_argument(where + ": expected an object with \"return\" and \"samples\"");
  rl::SampleEpisode e;
  check(fromJson(j.at("return"), e.total_return), " return");
  for (std::size_t i = 0; i < j.at("samples").size(); ++i) {
    const Json& s = j.at("samples")[i];
    const std::string at = " sample " + std::to_string(i);
    if (!s.is_object() || !s.contains("phi") || !s.contains("a") || !s.contains("r") ||
        !s.contains("terminal"))
      throw std::invalid_argument(where + at + ": expected phi, a, r and terminal");
    rl::FourTuple t;
    check(fromJson(s.at("phi"), t.phi), at + " phi");
    check(fromJson(s.at("a"), t.action), at + " a");
    check(fromJson(s.at("r"), t.reward), at + " r");
    check(fromJson(s.at("terminal"), t.terminal), at + " terminal");
    if (continuous) {
      if (!s.contains("u")) throw std::invalid_argument(where + at + ": no u");
      check(fromJson(s.at("u"), t.u), at + " u");
    }
    if (!t.terminal) {
      if (!s.contains("phi_next")) throw std::invalid_argument(where + at + ": no phi_next");
      check(fromJson(s.at("phi_next"), t.phi_next), at + " phi_next");
    }
    if (t.phi.size() != features || (!t.terminal && t.phi_next.size() != features))
      throw std::invalid_argument(where + at + ": phi has other than " + std::to_string(features) +
                                  " elements");
    e.samples.push_back(std::move(t));
  }
  return e;
}

}  // namespace

void FittedQIterationNode::saveState(Json& s) const {
  s["episodes"] = episodes_;
  s["iterations"] = iterations_;
  s["fit_error"] = fit_error_;
  Json ranked = Json::array();
  for (const rl::SampleEpisode& e : memory_->episodes()) ranked.push_back(episodeToJson(e));
  s["memory"] = std::move(ranked);
  s["running"] = episodeToJson(memory_->running());
}

void FittedQIterationNode::loadState(const Json& s) {
  try {
    if (!s.contains("memory") || !s.at("memory").is_array() || !s.contains("running"))
      throw std::invalid_argument("none saved");
    episodes_ = s.at("episodes").get<long>();
    iterations_ = s.at("iterations").get<int>();
    fit_error_ = s.at("fit_error").get<double>();
    const bool continuous = q_->actionDimension() > 0;
    std::vector<rl::SampleEpisode> ranked;
    for (std::size_t i = 0; i < s.at("memory").size(); ++i)
      ranked.push_back(episodeFromJson(s.at("memory")[i], q_->featureSize(), continuous,
                                       "episode " + std::to_string(i)));
    memory_->restore(std::move(ranked), episodeFromJson(s.at("running"), q_->featureSize(),
                                                        continuous, "running episode"));
  } catch (const std::exception& e) {
    fail(std::string("checkpoint: sample memory: ") + e.what());
  }
  samples_ = static_cast<int>(memory_->sampleCount());
}

}  // namespace skygraph
