// Sweeps under MPI: `mpirun -n K skygraph-run sweep FILE --mpi`. Rank 0 takes the sweep
// directory as runSweep does and hands runs out one at a time to ranks 1..K-1 as they come free
// (humanoid runs differ in length). Each worker runs its run in-process in a private scratch
// folder and sends the run directory's files to rank 0 at every checkpoint and at the end, so
// the workers need no shared file system and a rank that dies loses only the episodes since
// its run's last checkpoint. With `shared_fs` the workers write DIR/<cond>/seed-<s>/ in place.
// Compiled only with SKYGRAPH_MPI.
#pragma once

#include <filesystem>
#include <iosfwd>

#include "engine/core/registry.h"
#include "engine/sweep/sweep_runner.h"

namespace skygraph {

// Every rank calls it (it initializes and finalizes MPI, and reads the sweep file itself, so
// that only rank 0 reports a bad file). Rank 0 returns runSweep's exit codes; one rank alone is
// refused with 2 (rank 0 only schedules). Workers return 0, or 2 when they cannot take part.
int runMpiSweep(const std::filesystem::path& sweep_file, const NodeRegistry& registry,
                const SweepOptions& options, bool shared_fs, std::ostream& out,
                std::ostream& err);

}  // namespace skygraph
