// Statistics across several runs of one graph (seeds), aligned by episode index: point i uses
// every run that has reached episode i, so a run still in progress does not truncate the others.
#pragma once

#include <vector>

namespace skygraph::app {

struct RunStats {
  std::vector<double> mean;
  std::vector<double> stddev;  // sample standard deviation (n - 1); 0 where only one run counts
  std::vector<double> stderr_of_mean;
  std::vector<int> count;      // runs contributing to each index
};

// Non-finite values are left out of their index rather than poisoning it.
RunStats runStats(const std::vector<std::vector<double>>& runs);

}  // namespace skygraph::app
