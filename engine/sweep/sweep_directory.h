// A sweep's directory: what the local and the MPI sweep share (taking the directory, telling how
// far each run is from its files, the arguments of a run, the status the sweep reports), and
// reading it back (DIR/sweep.json holds the sweep file as it was run, so the summary, the report,
// skygraph-plot and the app know its conditions, seeds and claims without the sweep file).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "engine/sweep/sweep_file.h"

namespace skygraph {

// DIR of `--out`, or sweeps/<sweep file's stem>.
std::filesystem::path sweepDirectory(const std::filesystem::path& sweep_file,
                                     const std::filesystem::path& out_dir);

// Takes `dir` for this sweep: empty or new, or holding this same sweep (DIR/sweep.json's plan);
// refused while another sweep runs there (the flock on DIR/sweep.lock, shared for Slurm tasks).
// Returns the lock's descriptor, or -1 and the reason.
int takeSweepDirectory(const std::filesystem::path& dir, const std::filesystem::path& sweep_file,
                       const Sweep& sweep, bool shared, std::string& error);

// The episodes_done of the run's newest checkpoint, or -1 when it has none.
long newestCheckpoint(const std::filesystem::path& run_dir);

// Rows of episodes.csv so far (for the progress line; a checkpoint may count fewer).
long rowsWritten(const std::filesystem::path& run_dir);

// `skygraph-run run` arguments (without the program) of a run's first start, as the sweep
// records them in run.json.
std::vector<std::string> newRunArguments(const Sweep& sweep, const SweepCondition& condition,
                                         std::uint64_t seed,
                                         const std::filesystem::path& run_dir);

// The last line of a run's stderr that is no indented detail: why it failed.
std::string lastErrorLine(const std::string& log_text);

// Reads DIR/sweep.json into `sweep`. Returns an error naming the file (and, for a file that
// does not check, every problem as file:line:column), or empty.
std::string readSweepDirectory(const std::filesystem::path& dir, Sweep& sweep);

// DIR/status.json and the progress line, once a second or at the end.
class SweepStatus {
 public:
  SweepStatus(const Sweep& sweep, std::filesystem::path dir, size_t runs, size_t done_before,
              bool write_file, bool progress_line);
  // `episodes_done`: whole runs done and the rows of those still going.
  void report(size_t done, size_t running, size_t failed, long episodes_done, bool final,
              std::ostream& out);
  // True once a second: time for report().
  bool due();

 private:
  const Sweep& sweep_;
  std::filesystem::path dir_;
  size_t runs_, done_before_;
  bool write_file_, progress_line_;
  std::chrono::steady_clock::time_point t0_, last_;
};

}  // namespace skygraph
