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
  // Only the runs of this Slurm array task, in turn (one at a time unless `jobs` says more):
  // task K runs runs K*G to min((K+1)*G, runs) - 1 of G runs per task, runs counted in order
  // (conditions in order, seeds within each). Tasks run side by side, so they share the
  // directory and write no status.
  long task = -1;
  long runs_per_task = 0;  // G; 0: the sweep file's slurm.runs_per_task
};

// Exit codes as `skygraph-run`'s: 0 every run done, 2 bad input (another sweep's directory, a
// sweep already running there), 3 some run failed (the others ran; the summary lists it), 130
// interrupted (every worker stopped at a checkpoint; run it again to go on).
int runSweep(const std::filesystem::path& sweep_file, const Sweep& sweep, const SweepOptions& o,
             std::ostream& out, std::ostream& err);

// Writes DIR/sweep.sbatch, a Slurm array job with one task per G runs (memory from the sweep
// file's "slurm", time its time per run x G), that a cluster user submits as it is; takes DIR as
// runSweep does.
// `run_binary` and the files are named by absolute path, as the nodes see them.
int writeSlurmScript(const std::filesystem::path& sweep_file, const Sweep& sweep,
                     const SweepOptions& o, std::ostream& out, std::ostream& err);

// The first SIGINT/SIGTERM to a running sweep stops it (see runSweep).
void requestSweepStop();

}  // namespace skygraph
