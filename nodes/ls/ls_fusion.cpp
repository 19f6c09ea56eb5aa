#include "nodes/ls/ls_fusion.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "nodes/ls/ucb_boltzmann.h"

namespace skygraph::ls {

std::vector<std::string> checkParams(const FusionParams& p) {
  std::vector<std::string> problems;
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) problems.push_back(what);
  };
  need(p.f_ucb >= 0.0, "f_ucb must be at least 0");
  need(p.alpha_R > 0.0 && p.alpha_R <= 1.0, "alpha_R must be in (0, 1]");
  // N_LSBh > 1 is needed for valid reward statistics (section 6.4).
  need(p.n_lsbh > 1, "n_lsbh (N_LSBh) must be at least 2");
  need(p.n_lssp >= 1, "n_lssp (N_LSSp) must be at least 1");
  need(p.tau_lsd0 >= 0.0, "tau_lsd0 must be at least 0");
  need(p.tau_lsd_decay >= 0.0, "tau_lsd_decay must be at least 0");
  need(p.sigma_th > 0.0 && p.sigma_th <= 1.0, "sigma_th must be in (0, 1]");
  need(p.max_behaviors >= 1 && p.max_behaviors <= 20,
       "max_behaviors must be in 1..20 (the thesis's limit per task)");
  return problems;
}

LsFusion::LsFusion(FusionParams params, std::vector<SpacePair> spaces,
                   std::vector<FreeingDirection> directions)
    : params_(params), spaces_(std::move(spaces)), directions_(std::move(directions)) {
  auto problems = checkParams(params_);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  if (spaces_.empty()) throw std::invalid_argument("LS fusion needs at least one space pair");
  for (std::size_t i = 0; i < spaces_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (spaces_[i].id == spaces_[j].id)
        throw std::invalid_argument("space pair '" + spaces_[i].id + "' is given twice");
  for (const auto& d : directions_) {
    space(d.src);
    space(d.dest);
    if (d.src == d.dest)
      throw std::invalid_argument("a freeing direction from '" + d.src + "' to itself");
  }
}

const SpacePair& LsFusion::space(const std::string& id) const {
  for (const auto& s : spaces_)
    if (s.id == id) return s;
  throw std::invalid_argument("no space pair '" + id + "'");
}

bool LsFusion::has(const std::string& task, Strategy ls, const std::string& space,
                   const std::string& src) const {
  return std::any_of(behaviors_.begin(), behaviors_.end(), [&](const Behavior& b) {
    return b.task == task && b.ls == ls && b.space == space && b.src == src;
  });
}

bool LsFusion::hasAny(const std::string& task, Strategy ls, const std::string& space) const {
  return std::any_of(behaviors_.begin(), behaviors_.end(), [&](const Behavior& b) {
    return b.task == task && b.ls == ls && b.space == space;
  });
}

std::vector<Behavior> LsFusion::propose(const std::string& task,
                                        const ModelsAvailable& models) const {
  std::vector<Behavior> out;
  auto proposal = [&](Strategy ls, const SpacePair& s, const Behavior* src, std::string lineage) {
    Behavior b;
    b.task = task;
    b.ls = ls;
    b.space = s.id;
    b.lineage = std::move(lineage);
    if (src) {
      b.src = src->id;
      b.stats = src->stats;  // section 6.4.1: transfers start from the source's statistics
    }
    out.push_back(std::move(b));
  };
  for (const auto& s : spaces_) {
    // LS-scratch (6.5.1): one per command space with default BFs.
    if (params_.scratch && s.command && s.default_bfs && !hasAny(task, Strategy::scratch, s.id))
      proposal(Strategy::scratch, s, nullptr, "S(" + s.name() + ")");
    // LS-accelerating (6.5.2): from each trained module of the same spaces, once per source.
    if (params_.accelerating && s.command)
      for (const auto& b : behaviors_)
        if (b.task == task && b.space == s.id && b.stats.converged(params_.sigma_th) &&
            !has(task, Strategy::accelerating, s.id, b.id))
          proposal(Strategy::accelerating, s, &b, b.lineage + "->A");
    // LS-freeing (6.5.3): from each trained module of a direction's source, once per source.
    if (params_.freeing && s.command)
      for (const auto& d : directions_) {
        if (d.dest != s.id) continue;
        for (const auto& b : behaviors_)
          if (b.task == task && b.space == d.src && b.stats.converged(params_.sigma_th) &&
              !has(task, Strategy::freeing, s.id, b.id))
            proposal(Strategy::freeing, s, &b,
                     b.lineage + "->F(" + space(d.src).name() + "->" + s.name() + ")");
      }
    // LS-planning (6.5.4): one per discrete space with default BFs and models for the task.
    if (params_.planning && s.discrete && s.default_bfs && models && models(s.id, task) &&
        !hasAny(task, Strategy::planning, s.id))
      proposal(Strategy::planning, s, nullptr, "P(" + s.name() + ")");
  }
  return out;
}

LsFusion::Selection LsFusion::select(long n_eps, const std::string& task,
                                     const ModelsAvailable& models, fa::UniformRef uniform) {
  Selection sel;
  std::vector<int> existing;
  std::vector<RewardStatistics> stats;
  for (int i = 0; i < static_cast<int>(behaviors_.size()); ++i)
    if (behaviors_[i].task == task) {
      existing.push_back(i);
      stats.push_back(behaviors_[i].stats);
      sel.considered.push_back(behaviors_[i].id);
    }
  std::vector<Behavior> proposals = propose(task, models);
  for (auto& p : proposals) {
    stats.push_back(p.stats);
    sel.considered.push_back("new " + p.lineage);
  }
  if (stats.empty())
    throw std::runtime_error("task '" + task +
                             "': no behavior exists and no learning strategy can generate one");
  const double tau = lsdTemperature(params_.tau_lsd0, params_.tau_lsd_decay, n_eps);
  sel.probabilities = ucbBoltzmannProbabilities(stats, params_.f_ucb, tau);
  const int k = ucbBoltzmannSelect(stats, params_.f_ucb, tau, uniform);
  if (k < static_cast<int>(existing.size())) {
    current_ = existing[k];
    sel.index = current_;
    return sel;
  }
  Behavior next = std::move(proposals[k - existing.size()]);
  next.id = "B" + std::to_string(next_id_++);
  sel.considered[k] = next.id;
  const std::string next_id = next.id;
  behaviors_.push_back(std::move(next));
  sel.generated = true;
  // The limit: drop the task's module of lowest R_UCB other than B_next.
  for (;;) {
    int count = 0, worst = -1;
    double worst_ucb = std::numeric_limits<double>::infinity();
    for (int i = 0; i < static_cast<int>(behaviors_.size()); ++i) {
      if (behaviors_[i].task != task) continue;
      ++count;
      if (behaviors_[i].id == next_id) continue;
      const double u = behaviors_[i].stats.ucb(params_.f_ucb);
      if (u < worst_ucb) worst_ucb = u, worst = i;
    }
    if (count <= params_.max_behaviors || worst < 0) break;
    sel.removed.push_back(behaviors_[worst].id);
    behaviors_.erase(behaviors_.begin() + worst);
  }
  for (int i = 0; i < static_cast<int>(behaviors_.size()); ++i)
    if (behaviors_[i].id == next_id) current_ = i;
  sel.index = current_;
  return sel;
}

void LsFusion::endEpisode(double R) {
  if (current_ < 0) throw std::logic_error("LS fusion: an episode ended before any selection");
  behaviors_[current_].stats.update(R, params_.alpha_R);
  ++behaviors_[current_].episodes;
}

const Behavior* LsFusion::find(const std::string& id) const {
  for (const auto& b : behaviors_)
    if (b.id == id) return &b;
  return nullptr;
}

void LsFusion::restore(std::vector<Behavior> behaviors, int current, long next_id) {
  if (current < -1 || current >= static_cast<int>(behaviors.size()))
    throw std::invalid_argument("LS fusion state: the current behavior is out of range");
  behaviors_ = std::move(behaviors);
  current_ = current;
  next_id_ = next_id;
}

}  // namespace skygraph::ls
