// Slurm's time limits (sbatch --time): a sweep file gives one run's, and an array task that runs
// several runs in turn asks for that many times it.
#pragma once

#include <string>

namespace skygraph {

// The longest time per run a sweep file may ask for: a year.
constexpr long kMaxSlurmRunSeconds = 365L * 24 * 3600;

// Reads Slurm's forms "M", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S" (minutes and seconds below
// 60 where a larger field stands before them, hours below 24 after days) into seconds; false
// for anything else, for zero, and past kMaxSlurmRunSeconds.
bool parseSlurmTime(const std::string& text, long& seconds);

// "HH:MM:SS", or "D-HH:MM:SS" from a day on, as sbatch reads it.
std::string formatSlurmTime(long seconds);

}  // namespace skygraph
