// The reward statistics of a behavior module (thesis section 6.4.1): a forgetting mean of the
// per-episode performance R and of R^2 (eqs. 6.1-6.2), the deviation they give, and its maximum.
#pragma once

namespace skygraph::ls {

// R = sum_t r_t / T of one episode (section 6.4.1): the reward per second, which ranks behaviors
// better than the return early in learning, when episodes end at different times.
// T <= 0 (an episode that ended before any time passed) gives 0.
double episodePerformance(double reward_sum, double duration);

struct RewardStatistics {
  double mean = 0.0;       // R-bar_B
  double mean_square = 0.0;  // R^2-bar_B
  double sigma_max = 0.0;  // sigma-bar_max B: the largest sigma-bar_B seen at an episode's end

  // Eqs. 6.1-6.2 with learning rate alpha_R, then sigma_max. Throws std::invalid_argument for
  // alpha_R outside (0, 1] or a non-finite R.
  void update(double R, double alpha_R);
  // sigma-bar_B = (R^2-bar - R-bar^2)^(1/2); 0 where rounding makes the difference negative.
  double sigma() const;
  // Eq. 6.3: R_UCB = R-bar + f_UCB sigma-bar.
  double ucb(double f_ucb) const { return mean + f_ucb * sigma(); }
  // Condition (2) of LS-accelerating and LS-freeing (section 6.5.2): sigma / sigma_max <
  // sigma_th, "trained enough". A module whose deviation was never above 0 has not been
  // observed to converge, so it is not.
  bool converged(double sigma_th) const;
};

}  // namespace skygraph::ls
