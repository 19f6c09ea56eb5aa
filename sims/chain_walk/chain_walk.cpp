#include "sims/chain_walk/chain_walk.h"

namespace skygraph {

void ChainWalk::onAct(const ActionIndex& a) {
  const int last = length() - 1;
  if (state_ == 0 || state_ == last) return;  // already at an end: the episode is over
  int move = a.value == 0 ? -1 : 1;
  if (rng().uniform() < slip()) move = -move;
  state_ += move;
  double r = step_reward();
  if (state_ == last) r += goal_reward();
  if (state_ == 0) r += fail_reward();
  reward.emit(r);
  if (state_ == 0 || state_ == last) end.emit({"finished"});
}

}  // namespace skygraph
