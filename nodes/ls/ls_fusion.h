// Algorithm 5 (thesis section 6.4): every N_LSBh episodes the behavior learning strategies
// propose new behavior modules for each space pair (U, X), UCB-Boltzmann selection picks
// B_next among the existing and the proposed ones, and only a selected new one joins B. The
// episode's R then updates B_next's statistics (line 15).
//
// This is the decision, kept apart from the modules it decides on: a proposal is a Behavior
// record, and the caller builds the modules of the one that is selected (the others are never
// built, so proposing costs nothing).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "nodes/fa/selection.h"
#include "nodes/ls/behavior.h"

namespace skygraph::ls {

// A pair (U, X) of section 6.4: here, one DoF configuration's command and state spaces.
struct SpacePair {
  std::string id;           // e.g. "s3"
  bool command = true;      // U is a command space U~ (what scratch, accelerating, freeing use)
  bool default_bfs = true;  // X has default BFs (X_16 has none: no scratch module there)
  bool discrete = false;    // U is a discrete action space (what planning uses)
  std::string label;        // in lineages, e.g. "3" for S(3)->F(3->5); empty: the id
  const std::string& name() const { return label.empty() ? id : label; }
};

// Freeing is possible from space `src` to space `dest` (section 6.5.3).
struct FreeingDirection {
  std::string src;
  std::string dest;
};

// Section 6.6.2's values are the defaults.
struct FusionParams {
  double f_ucb = 2.0;
  double alpha_R = 0.05;
  int n_lsbh = 10;  // N_LSBh
  int n_lssp = 20;  // N_LSSp
  double tau_lsd0 = 20.0;
  double tau_lsd_decay = 0.004;  // delta_tau_lsd
  double sigma_th = 0.2;
  int max_behaviors = 20;  // per task (the footnote of algorithm 5)
  bool scratch = true, accelerating = true, freeing = true, planning = true;
};

// Problems of a parameter set, each naming the parameter; empty when usable.
std::vector<std::string> checkParams(const FusionParams& p);

// Tells whether a dynamics and a reward model exist for (space, task) (LS-planning's condition).
using ModelsAvailable = std::function<bool(const std::string& space, const std::string& task)>;

class LsFusion {
 public:
  // Throws std::invalid_argument for bad parameters, a space id given twice, or a direction
  // naming an unknown space or freeing a space to itself.
  LsFusion(FusionParams params, std::vector<SpacePair> spaces,
           std::vector<FreeingDirection> directions);

  const FusionParams& params() const { return params_; }
  const std::vector<SpacePair>& spaces() const { return spaces_; }
  const std::vector<FreeingDirection>& directions() const { return directions_; }

  // Lines 2 and 5: whether episode n_eps (0-based) runs the supplementary or the behavior LSs.
  // The first episode selects too, so that there is a behavior to run it with.
  bool supplementsAt(long n_eps) const { return n_eps % params_.n_lssp == 0; }
  bool selectsAt(long n_eps) const {
    return current_ < 0 || n_eps % params_.n_lsbh == 0;
  }

  // Lines 7-10: what the behavior LSs would generate for `task` now, in the order spaces x LSs.
  // Ids are left empty; select() gives the chosen one its id.
  std::vector<Behavior> propose(const std::string& task, const ModelsAvailable& models) const;

  struct Selection {
    int index = -1;           // B_next in behaviors()
    bool generated = false;   // B_next was proposed at this selection (its modules must be built)
    std::vector<std::string> removed;  // ids dropped by the limit of max_behaviors
    // Who was considered (existing ones of the task first, then the proposals) and pi(B).
    std::vector<std::string> considered;
    Eigen::VectorXd probabilities;
  };
  // Lines 6-13 at episode n_eps: tau_lsd from n_eps; one uniform draw.
  Selection select(long n_eps, const std::string& task, const ModelsAvailable& models,
                   fa::UniformRef uniform);

  // Line 15: R of the episode B_next ran; counts the episode. Throws std::logic_error before
  // any selection.
  void endEpisode(double R);

  const std::vector<Behavior>& behaviors() const { return behaviors_; }
  const Behavior* current() const { return current_ < 0 ? nullptr : &behaviors_[current_]; }
  const Behavior* find(const std::string& id) const;

  // For checkpoints: the whole state is the behaviors, the current index and the id counter.
  void restore(std::vector<Behavior> behaviors, int current, long next_id);
  long nextId() const { return next_id_; }

 private:
  const SpacePair& space(const std::string& id) const;
  bool has(const std::string& task, Strategy ls, const std::string& space,
           const std::string& src) const;
  bool hasAny(const std::string& task, Strategy ls, const std::string& space) const;

  FusionParams params_;
  std::vector<SpacePair> spaces_;
  std::vector<FreeingDirection> directions_;
  std::vector<Behavior> behaviors_;
  int current_ = -1;
  long next_id_ = 0;
};

}  // namespace skygraph::ls
