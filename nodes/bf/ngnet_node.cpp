#include "nodes/bf/ngnet_node.h"

#include <cmath>
#include <stdexcept>

#include "engine/core/cancel_check.h"
#include "engine/core/graph.h"
#include "nodes/bf/bf_file.h"
#include "nodes/bf/spring_damper_cache.h"

namespace skygraph {

bf::GridSpec NGnetNode::spec() const {
  bf::GridSpec s;
  s.min = min();
  s.max = max();
  for (Eigen::Index i = 0; i < counts().size(); ++i) s.count.push_back(static_cast<int>(counts()[i]));
  s.width_factor = width_factor();
  s.inverse_variance = inverse_variance();
  return s;
}

std::vector<ConfigProblem> NGnetNode::configure() {
  std::vector<ConfigProblem> problems;
  from_file_.clear();
  if (allocation() == "file") {
    if (bf_file().empty()) return {{"bf_file", "allocation \"file\" needs the BF file's name"}};
    std::string error;
    if (!bf::readBfFile(inputPath(bf_file()), from_file_, error, &from_file_state_))
      return {{"bf_file", error}};
    size_ = static_cast<int>(from_file_.size());
    return {};
  }
  const Eigen::Index d = min().size();
  if (d == 0) problems.push_back({"min", "needs one value per state dimension"});
  if (max().size() != d)
    problems.push_back({"max", "has " + std::to_string(max().size()) + " values, min has " +
                                   std::to_string(d)});
  if (allocation() == "spring_damper") {
    if (count() < 1) problems.push_back({"count", "the spring-damper allocation needs K >= 1 BFs"});
    for (Eigen::Index i = 0; i < std::min(d, max().size()); ++i)
      if (!(min()[i] <= max()[i]))
        problems.push_back({"max", "is below min in dimension " + std::to_string(i)});
    size_ = count();
    return problems;
  }
  if (counts().size() != d)
    problems.push_back({"counts", "has " + std::to_string(counts().size()) + " values, min has " +
                                      std::to_string(d)});
  for (Eigen::Index i = 0; i < counts().size(); ++i)
    if (counts()[i] != std::floor(counts()[i]))
      problems.push_back({"counts", "must be whole numbers"});
  if (inverse_variance().size() != 0 && inverse_variance().size() != d)
    problems.push_back({"inverse_variance", "needs " + std::to_string(d) + " values or none"});
  for (Eigen::Index i = 0; i < inverse_variance().size(); ++i)
    if (inverse_variance()[i] <= 0)
      problems.push_back({"inverse_variance", "must be > 0: a zero makes the covariance singular"});
  if (problems.empty() && noise_inverse_covariance() > 0 && inverse_variance().size() != 0) {
    const double smallest = inverse_variance().minCoeff() - noise_inverse_variance();
    if (noise_inverse_covariance() >= smallest)
      problems.push_back({"noise_inverse_covariance",
                          "must stay below the smallest diagonal of Sigma^-1 after noise (" +
                              formatNumber(smallest) + ") to keep covariances positive definite"});
  }
  if (!problems.empty()) return problems;
  try {
    const auto bfs_ = bf::gridAllocation(spec());
    if (auto errors = bf::validate(bfs_); !errors.empty()) return {{"", errors.front()}};
    size_ = static_cast<int>(bfs_.size());
  } catch (const std::invalid_argument& e) {
    return {{"", e.what()}};
  }
  return {};
}

std::vector<bf::Gaussian> NGnetNode::allocate() {
  if (allocation() == "file") return from_file_;
  if (allocation() == "spring_damper") {
    bf::SpringDamperSpec sd;
    sd.count = count();
    sd.min = min();
    sd.max = max();
    try {
      const bf::SpringDamperResult r = bf::cachedSpringDamperAllocation(
          sd, [this] { return rng().uniform(); },
          [] { return cancelRequested(); });
      if (!r.converged)
        warn("the spring-damper allocation stopped after " + std::to_string(r.iterations) +
             " iterations before it settled");
      return bf::springDamperGaussians(r, sigma_factor());
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    } catch (const bf::AllocationCancelled& e) {
      fail(e.what());
    }
  }
  bf::GridNoise noise{noise_center(), noise_inverse_variance(), noise_inverse_covariance()};
  const bool noisy = noise.center > 0 || noise.inverse_variance > 0 || noise.inverse_covariance > 0;
  std::vector<bf::Gaussian> g = noisy ? bf::gridAllocation(spec(), noise, [this] { return rng().uniform(); })
                                      : bf::gridAllocation(spec());
  if (auto errors = bf::validate(g); !errors.empty()) fail("after noise: " + errors.front());
  return g;
}

void NGnetNode::reset() {
  net_ = std::make_unique<bf::NGnet>(allocate());
  size_ = static_cast<int>(net_->size());
  last_x_.resize(0);
  // A BF set for one state space must not be fed another: refuse before the first episode.
  if (state.linked() && state.get().size() != net_->dimension()) {
    const std::string source = allocation() == "file" ? "parameter 'bf_file': the BFs of '" +
                                                            bf_file() + "' have"
                                                      : "the BFs have";
    fail(source + " dimension " + std::to_string(net_->dimension()) + ", but `state` has " +
         std::to_string(state.get().size()) + " values");
  }
  // Nor BFs of another state of the same size (another DoF configuration, state convention).
  const std::string here = state.sourceMeaning();
  if (allocation() == "file" && !from_file_state_.empty() && !here.empty() && from_file_state_ != here)
    fail("parameter 'bf_file': the BFs of '" + bf_file() + "' were allocated over \"" +
         from_file_state_ + "\", but `state` is \"" + here + "\"");
  if (!save_bfs().empty()) {
    std::string why = "no run directory";
    if (!graph() ||
        !graph()->writeOutput(save_bfs(), bf::bfFileText(net_->bfs(), allocation(), here), why))
      warn("parameter 'save_bfs': the BFs are not saved: " + why);
  }
}

const bf::NGnet& NGnetNode::network() {
  if (!net_) fail("the basis functions are read before the run started");
  return *net_;
}

const Eigen::VectorXd& NGnetNode::computeFeatures() {
  const Eigen::VectorXd& x = state.get();
  if (last_x_.size() != x.size() || last_x_ != x) {
    if (x.size() != network().dimension())
      fail("state has " + std::to_string(x.size()) + " elements; the BFs have " +
           std::to_string(network().dimension()));
    net_->features(x, phi_);
    last_x_ = x;
  }
  return phi_;
}

void NGnetNode::saveState(Json& s) const {
  Json bfs_json = Json::array();
  for (const auto& g : net_->bfs()) bfs_json.push_back({{"mu", toJson(g.mu)}, {"sigma", toJson(g.sigma)}});
  s["bfs"] = std::move(bfs_json);
}

void NGnetNode::loadState(const Json& s) {
  std::vector<bf::Gaussian> g;
  for (const Json& b : s.at("bfs")) {
    bf::Gaussian x;
    if (auto err = fromJson(b.at("mu"), x.mu)) fail("checkpoint: " + *err);
    if (auto err = fromJson(b.at("sigma"), x.sigma)) fail("checkpoint: " + *err);
    g.push_back(std::move(x));
  }
  // In place: modules that took `bfs` at reset (a MixFS model, the reward model) hold a
  // reference to this object.
  if (net_)
    *net_ = bf::NGnet(std::move(g));
  else
    net_ = std::make_unique<bf::NGnet>(std::move(g));
  size_ = static_cast<int>(net_->size());
  last_x_.resize(0);
}

}  // namespace skygraph
