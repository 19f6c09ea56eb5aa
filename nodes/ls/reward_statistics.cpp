#include "nodes/ls/reward_statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skygraph::ls {

double episodePerformance(double reward_sum, double duration) {
  return duration > 0.0 ? reward_sum / duration : 0.0;
}

void RewardStatistics::update(double R, double alpha_R) {
  if (!(alpha_R > 0.0 && alpha_R <= 1.0))
    throw std::invalid_argument("alpha_R must be in (0, 1], not " + std::to_string(alpha_R));
  if (!std::isfinite(R)) throw std::invalid_argument("the episode's R is not finite");
  mean = alpha_R * R + (1.0 - alpha_R) * mean;
  mean_square = alpha_R * R * R + (1.0 - alpha_R) * mean_square;
  sigma_max = std::max(sigma_max, sigma());
}

double RewardStatistics::sigma() const {
  return std::sqrt(std::max(0.0, mean_square - mean * mean));
}

bool RewardStatistics::converged(double sigma_th) const {
  return sigma_max > 0.0 && sigma() / sigma_max < sigma_th;
}

}  // namespace skygraph::ls
