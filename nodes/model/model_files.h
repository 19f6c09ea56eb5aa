// The files of chapter 5's prior knowledge, each checked as graph files are (every problem as
// file:line:column: message):
//
// Reward sources (section 5.4.2):
//   {"skygraph_reward_sources": 1, "sources": [{"x": [x1, x2], "reward": 1.0}, ...]}
// A dynamics model an earlier run saved (`save_model`), reused by section 5.4.1:
//   {"skygraph_model": 1, "kind": "MixFS", "state_dimension": D, "actions": A, "features": K,
//    "state": "...", "dF": [...], "A": [...], "B": [...], "d": [...]}  (one entry per action)
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "nodes/model/feature_dynamics.h"

namespace skygraph::model {

struct RewardSource {
  Eigen::VectorXd x;
  double reward = 0;
};

// Reads a reward-source file; every x must have the size of `state_min` and lie inside
// [state_min, state_max] elementwise (the task's state space). On failure returns false with
// `error` as "file:line:column: what".
bool readRewardSources(const std::filesystem::path& path, const Eigen::VectorXd& state_min,
                       const Eigen::VectorXd& state_max, std::vector<RewardSource>& sources,
                       std::string& error);

// What section 5.4.1 reuses of a saved MixFS model: A_a and d_a per action.
struct ReusedDynamics {
  int state_dimension = 0;
  int actions = 0;
  std::string state;  // what its state was (a port meaning), when recorded
  std::vector<Eigen::MatrixXd> A;
  std::vector<Eigen::VectorXd> d;
};

bool readReusedDynamics(const std::filesystem::path& path, ReusedDynamics& out,
                        std::string& error);

// The text of a model file for `model`; `state` is left out when empty.
std::string mixfsFileText(const MixFSDynamics& model, const std::string& state);

}  // namespace skygraph::model
