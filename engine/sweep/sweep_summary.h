// What a sweep found: per condition, over its seeds, the per-episode mean return with its
// spread, the thesis's low-pass filter of it, window means, and the verdict of each claim.
// Computed in memory for `summarize`, the report and skygraph-plot alike, so all three show
// the same numbers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "engine/core/json_value.h"
#include "engine/sweep/sweep_file.h"

namespace skygraph {

// The two-sided 95% quantile of Student's t with `df` degrees of freedom (1.96 for large df).
double t95(std::size_t df);

// The thesis's low-pass filter ("a low-pass filter with a time constant of T episodes"): the
// first-order filter y += (1 - exp(-1/T)) (x - y) from y = x[0]. T = 0 returns x.
std::vector<double> lowPass(const std::vector<double>& x, double time_constant);

// The first episode from which `filtered` stays at or above `fraction` of its last value; the
// length of `filtered` when that last value is not above 0 (or `filtered` is empty).
long learningSpeed(const std::vector<double>& filtered, double fraction);

// The mean of values from several seeds with its spread.
struct SeedStat {
  double mean = 0, sd = 0, se = 0;
  double half = 0;     // half-width of the 95% interval of the mean (Student's t)
  std::size_t n = 0;   // seeds
};
SeedStat seedStat(const std::vector<double>& values);

struct LearningSpeed {
  double episode = 0;           // of the mean curve; the episode count when it never settles
  double low = 0, high = 0;     // 95% bootstrap interval
  std::size_t runs = 0;
};

struct WindowMean {
  long first = 0, last = 0;  // episodes, inclusive
  SeedStat stat;             // of each seed's mean over the window, for seeds that ran that far
};

struct ConditionSummary {
  std::string id;
  std::vector<SeedStat> episodes;  // per episode, over the seeds that reached it
  std::vector<double> filtered;    // the means, low-pass filtered as the thesis's figures
  std::vector<WindowMean> windows;
  // With Sweep::speed_fraction: the learning speed of the filtered mean return (learningSpeed()
  // of `filtered`, over the runs that finished), and its 95% interval from 1000 bootstrap
  // resamples of those runs (a fixed seed: the same numbers every time).
  LearningSpeed speed;
  std::vector<std::uint64_t> seeds_incomplete;  // with fewer rows than the sweep's episodes
  std::size_t runs_begun = 0;                   // runs with at least one episode
  // The modules' warnings in the runs' events.jsonl (an unstable simulation, a BF allocation
  // that did not settle, ...): how many, in how many runs, and the first one.
  std::size_t warnings = 0;
  std::size_t runs_warned = 0;
  std::string first_warning;  // "seed 3, episode 12, robot: the simulation became unstable ..."
};

struct ClaimVerdict {
  SweepClaim claim;
  bool holds = false;
  // "dcob 0.1529 ± 0.1104 (25 seeds) vs r-16 -0.5301 ± 0.006514 (25 seeds), episodes 100-199"
  std::string numbers;
};

struct SweepSummary {
  std::vector<ConditionSummary> conditions;  // in the sweep's order
  std::vector<ClaimVerdict> claims;
  Json failures = Json::array();  // DIR/failures.json: runs that failed
  bool complete() const;           // every run has every episode
  std::size_t runsBegun() const;
};

// Reads the runs' episodes.csv files under DIR (a sweep directory of `sweep`).
SweepSummary summarizeRuns(const std::filesystem::path& dir, const Sweep& sweep);

// Four significant digits, as the summary and the report print their numbers.
std::string summaryNumber(double v);

// The Markdown table of window means, a row per condition (its complete seeds, then each window
// as mean ± 95% half-width (seeds)), for summary.md and the report alike.
std::string windowMeansTable(const Sweep& sweep, const SweepSummary& summary);

// Reads DIR (a sweep directory) and writes DIR/summary/: <condition>.csv (episode, mean, std,
// stderr, ci95_low, ci95_high, count, filtered), summary.json and summary.md. Returns 0, 2 when
// DIR is no sweep directory, or 1 when a claim does not hold or runs are missing.
int summarizeSweep(const std::filesystem::path& dir, std::ostream& out, std::ostream& err);

}  // namespace skygraph
