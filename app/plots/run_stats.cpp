#include "app/plots/run_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skygraph::app {

RunStats runStats(const std::vector<std::vector<double>>& runs) {
  std::size_t length = 0;
  for (const auto& r : runs) length = std::max(length, r.size());

  RunStats s;
  s.mean.resize(length);
  s.stddev.resize(length);
  s.stderr_of_mean.resize(length);
  s.count.resize(length);
  for (std::size_t i = 0; i < length; ++i) {
    // Two passes: the one-pass sum-of-squares form loses the spread of returns near 1.
    int n = 0;
    double sum = 0.0;
    for (const auto& r : runs) {
      if (i < r.size() && std::isfinite(r[i])) {
        sum += r[i];
        ++n;
      }
    }
    if (n == 0) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      s.mean[i] = s.stddev[i] = s.stderr_of_mean[i] = nan;
      continue;
    }
    const double mean = sum / n;
    double sq = 0.0;
    for (const auto& r : runs) {
      if (i < r.size() && std::isfinite(r[i])) sq += (r[i] - mean) * (r[i] - mean);
    }
    const double sd = n > 1 ? std::sqrt(sq / (n - 1)) : 0.0;
    s.mean[i] = mean;
    s.stddev[i] = sd;
    s.stderr_of_mean[i] = sd / std::sqrt(static_cast<double>(n));
    s.count[i] = n;
  }
  return s;
}

}  // namespace skygraph::app
