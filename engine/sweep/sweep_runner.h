// Runs a sweep on this machine: every (condition, seed) is an ordinary `skygraph-run run` in
// its own process and run directory, N at a time. Running the same sweep again skips what is
// done and resumes what is not, from each run's newest checkpoint.
#pragma once

#include <filesystem>
#include <iosfwd>

#include "engine/sweep/sweep_file.h"

namespace skygraph {

struct SweepOptions {
  std::filesystem::path out_dir;     // default: sweeps/<sweep file's stem>
  int jobs = 0;                      // processes at a time; 0: one per core
  std::filesystem::path run_binary;  // the skygraph-run that runs each run
  bool progress = false;             // a progress line (for terminals)
};

// Exit codes as `skygraph-run`'s: 0 every run done, 2 bad input (another sweep's directory, a
// sweep already running there), 3 some run failed (the others ran; the summary lists it), 130
// interrupted (every worker stopped at a checkpoint; run it again to go on).
int runSweep(const std::filesystem::path& sweep_file, const Sweep& sweep, const SweepOptions& o,
             std::ostream& out, std::ostream& err);

// The first SIGINT/SIGTERM to a running sweep stops it (see runSweep).
void requestSweepStop();

}  // namespace skygraph
