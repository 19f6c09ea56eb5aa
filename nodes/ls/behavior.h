// A behavior module's information (thesis section 6.5): Task, LS, U, X, Src and its reward
// statistics. The module itself (BFs, action space, value function, learner) lives in the
// graph; this is what LS fusion decides on.
#pragma once

#include <string>
#include <string_view>

#include "nodes/ls/reward_statistics.h"

namespace skygraph::ls {

// The behavior learning strategies of section 6.5.
enum class Strategy { scratch, accelerating, freeing, planning };

// "scratch", "accelerating", "freeing", "planning".
std::string_view strategyName(Strategy s);
// The letter of the thesis's lineage notation (section 6.6.2): S, A, F; P for planning.
char strategyLetter(Strategy s);

struct Behavior {
  std::string id;    // the module group's id in the graph, unique over the run
  std::string task;  // Task^(B)
  Strategy ls = Strategy::scratch;  // LS^(B)
  std::string space;  // (U^(B), X^(B)): the id of a space pair, e.g. "3" for 3-DoF
  std::string src;    // Src^(B): the source behavior's id; empty for scratch and planning
  std::string lineage;  // e.g. "S(3)->F(3->5)->A", as in table 6.1
  RewardStatistics stats;
  long episodes = 0;  // N_epsB: episodes this behavior has run
};

}  // namespace skygraph::ls
