// Headless runs: a run directory with the frozen graph, run.json, episodes.csv, events.jsonl
// and checkpoints, written as the run goes so that it can be resumed from its last checkpoint.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/registry.h"

namespace skygraph {

enum ExitCode : int { kExitOk = 0, kExitBadInput = 2, kExitRunFailed = 3, kExitInterrupted = 130 };

struct RunOptions {
  std::filesystem::path graph_file;
  std::optional<long> episodes;        // default: the graph's run.episodes, else 100
  std::optional<std::uint64_t> seed;   // default: the graph's run.seed, else 1
  std::filesystem::path out_dir;       // default: runs/<graph>-<time>
  std::vector<std::pair<std::string, std::string>> sets;
  long checkpoint_every = 0;           // episodes; 0: only at the end and on interrupt
  int keep_checkpoints = 3;
  long max_modules = 1000000;          // see LoadOptions::max_modules
  bool progress = false;               // a progress line (for terminals)
  std::vector<std::string> arguments;  // recorded in run.json
  // Called after each checkpoint of --checkpoint-every is written (episodes done): an MPI
  // sweep's worker sends the run directory to rank 0 from here.
  std::function<void(long)> on_checkpoint;
};

// The first SIGINT/SIGTERM ends the run after the current episode with a checkpoint; the second
// also cuts the episode short.
void installInterruptHandlers();
void requestInterrupt();
void clearInterrupt();

int startRun(const RunOptions& options, const NodeRegistry& registry, std::ostream& out,
             std::ostream& err);
// `episodes`: the total to reach (default: the run's original target).
int resumeRun(const std::filesystem::path& dir, std::optional<long> episodes, bool progress,
              const NodeRegistry& registry, std::ostream& out, std::ostream& err,
              const std::function<void(long)>& on_checkpoint = {});

// H:MM:SS, for the ETA of a progress line; "?" when not known.
std::string hoursMinutesSeconds(double seconds);

// The version written into run.json and printed by `skygraph-run --version`.
const char* skygraphVersion();

}  // namespace skygraph
