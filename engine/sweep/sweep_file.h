// Sweep files (`*.sweep.json`): the conditions x seeds of one comparison of the thesis, each run
// an ordinary run of a graph with `--set` values and a seed. Checked as graph files are: every
// problem names file:line:column.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/json_value.h"
#include "engine/core/registry.h"
#include "engine/file/problems.h"

namespace skygraph {

struct SweepCondition {
  std::string id;  // a folder name: DIR/<id>/seed-<s>/
  std::filesystem::path graph;  // absolute
  std::vector<std::pair<std::string, std::string>> sets;  // NAME, JSON text of the value
  int line = 0;  // of its entry in the sweep file, for messages
};

// A statement the sweep checks once it has run, with the thesis's words it stands for.
struct SweepClaim {
  // Faster: the condition's learning speed (see Sweep::speed_fraction) is an earlier episode
  // than the other's.
  enum class Kind { Above, Below, AtLeast, AtMost, Faster };
  std::string text;    // "DCOB above R64 over episodes 100-199"
  std::string thesis;  // the thesis's words
  Kind kind = Kind::Above;
  std::string condition;  // the condition whose mean return is judged
  std::string other;      // Above/Below/Faster: the condition it is compared with
  double value = 0;       // AtLeast/AtMost: the bound
  long first = 0, last = 0;  // episodes, inclusive (not for Faster)
};

struct Sweep {
  std::string name;
  std::string description;
  std::string figure;  // the thesis figure it reproduces, e.g. "4.4"
  std::vector<SweepCondition> conditions;
  std::vector<std::uint64_t> seeds;
  long episodes = 0;
  long checkpoint_every = 0;
  std::vector<std::pair<long, long>> windows;  // summary windows, episodes inclusive
  double filter_episodes = 0;  // time constant of the thesis's low-pass filter; 0: none
  // Learning speed (issue: figure 5.2): per run, the first episode from which its low-pass
  // filtered return stays at or above speed_fraction of the filtered return's final value.
  // 0: not measured.
  double speed_fraction = 0;
  std::vector<SweepClaim> claims;
  long slurm_time_s = 24 * 3600;  // per run
  std::string slurm_memory = "2G";
  long slurm_runs_per_task = 1;  // runs one array task runs in turn
  Json source;  // the file's JSON, as written into the sweep's directory
};

constexpr int kSweepFormatVersion = 1;
// Runs per Slurm array task, at most: the task's time request is this many runs' times.
constexpr long kMaxRunsPerTask = 100000;

// Reads and checks `file`: its shape, and that every condition's graph loads with its `set`
// values (a name the graph lacks, a value of the wrong type). Graph paths are relative to the
// sweep file's folder.
Problems readSweepFile(const std::filesystem::path& file, const NodeRegistry& registry,
                       Sweep& sweep);
// The checks of the file alone, without loading the graphs (`label` names it in messages,
// graph paths are relative to `base`).
Problems parseSweep(std::string_view text, const std::string& label,
                    const std::filesystem::path& base, Sweep& sweep);

// Where a run of the sweep lives under its directory, and the JSON that says what the sweep
// runs (conditions with their graphs and values, seeds, episodes): two sweeps are the same when
// their plans are.
std::filesystem::path runPath(const std::filesystem::path& dir, const SweepCondition& c,
                              std::uint64_t seed);
Json sweepPlan(const Sweep& sweep);

// The title of the sweep's figure: "Figure 4.4: " and its name, unless the name starts so.
std::string sweepTitle(const Sweep& sweep);

}  // namespace skygraph
