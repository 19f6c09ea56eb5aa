// What a sweep found: per condition, over its seeds, the per-episode mean return with its
// spread, the thesis's low-pass filter of it, window means, and the verdict of each claim.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <vector>

namespace skygraph {

// The two-sided 95% quantile of Student's t with `df` degrees of freedom (1.96 for large df).
double t95(std::size_t df);

// The thesis's low-pass filter ("a low-pass filter with a time constant of T episodes"): the
// first-order filter y += (1 - exp(-1/T)) (x - y) from y = x[0]. T = 0 returns x.
std::vector<double> lowPass(const std::vector<double>& x, double time_constant);

// Reads DIR (a sweep directory) and writes DIR/summary/: <condition>.csv (episode, mean, std,
// stderr, ci95_low, ci95_high, count, filtered), summary.json and summary.md. Returns 0, 2 when
// DIR is no sweep directory, or 1 when a claim does not hold or runs are missing.
int summarizeSweep(const std::filesystem::path& dir, std::ostream& out, std::ostream& err);

}  // namespace skygraph
