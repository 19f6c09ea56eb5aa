// What a sweep costs over running its runs yourself, on this machine:
//  - 1000 Maze2D runs of 10 episodes (short runs: what the sweep adds to each run weighs most)
//    as a sweep with one job, against one process running them back to back;
//  - a humanoid crawl sweep with 1 and 2 jobs (throughput ratio), and the scheduling overhead:
//    the sweep with one job against the same runs back to back in one process;
//  - with MPI, the same sweep under `mpirun -n 3` (rank 0 schedules, 2 workers) against 1 job.
//   build/bin/bench_sweep [--short-runs N] [--humanoid-runs N] [--humanoid-episodes E]
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/run/episodes_csv.h"
#include "engine/run/runner.h"
#include "engine/sweep/sweep_runner.h"
#include "nodes/register_all.h"

namespace fs = std::filesystem;
using namespace skygraph;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

fs::path writeSweep(const fs::path& dir, const std::string& graph, long seeds, long episodes) {
  fs::create_directories(dir);
  const fs::path file = dir / "bench.sweep.json";
  std::ofstream(file) << R"({"skygraph_sweep": 1, "name": "bench", "episodes": )" << episodes
                      << R"(, "seeds": {"first": 1, "count": )" << seeds
                      << R"(}, "conditions": [{"id": "c", "graph": ")" << graph << R"("}]})";
  return file;
}

// The sweep's wall time, or -1.
double sweep(const fs::path& file, const fs::path& out, int jobs, const NodeRegistry& reg) {
  Sweep s;
  if (Problems p = readSweepFile(file, reg, s); !p.empty()) {
    std::fprintf(stderr, "%s", formatProblems(p).c_str());
    return -1;
  }
  SweepOptions o;
  o.out_dir = out;
  o.jobs = jobs;
  o.run_binary = SKYGRAPH_RUN_BINARY;
  std::ostringstream sink;
  const double t0 = now();
  const int code = runSweep(file, s, o, sink, sink);
  if (code != 0) {
    std::fprintf(stderr, "sweep failed (%d): %s\n", code, sink.str().c_str());
    return -1;
  }
  return now() - t0;
}

// Seeds 1..runs of `graph` run one after the other in this process, each writing its run
// directory as skygraph-run does: what a sweep with one job is measured against. Seconds, or -1.
double backToBack(const std::string& graph, long runs, long episodes, const fs::path& dir,
                  const NodeRegistry& reg) {
  const double t0 = now();
  for (long seed = 1; seed <= runs; ++seed) {
    RunOptions o;
    o.graph_file = graph;
    o.episodes = episodes;
    o.seed = static_cast<std::uint64_t>(seed);
    o.out_dir = dir / std::to_string(seed);
    std::ostringstream sink;
    if (startRun(o, reg, sink, sink) != kExitOk) {
      std::fprintf(stderr, "run failed: %s\n", sink.str().c_str());
      return -1;
    }
  }
  return now() - t0;
}

#ifdef SKYGRAPH_MPIRUN
// The wall time the run itself took: the last row's wall_time.
double runTime(const fs::path& run) {
  std::vector<EpisodeRow> rows;
  readEpisodesCsv(run, rows);
  return rows.empty() ? 0 : rows.back().wall_time;
}

// `mpirun -n 3 skygraph-run sweep FILE --mpi`'s wall time, mpirun's start and end included, or -1.
double mpiSweep(const fs::path& file, const fs::path& out) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // mpirun refuses root without these
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const std::string cmd = std::string(SKYGRAPH_MPIRUN) + " -n 3 --oversubscribe '" +
                          SKYGRAPH_RUN_BINARY + "' sweep '" + file.string() + "' --mpi --out '" +
                          out.string() + "' >/dev/null";
  const double t0 = now();
  const int status = std::system(cmd.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "mpirun failed: %s\n", cmd.c_str());
    return -1;
  }
  return now() - t0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  long short_runs = 1000, humanoid_runs = 4, humanoid_episodes = 6;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--short-runs")) short_runs = std::atol(argv[i + 1]);
    if (!std::strcmp(argv[i], "--humanoid-runs")) humanoid_runs = std::atol(argv[i + 1]);
    if (!std::strcmp(argv[i], "--humanoid-episodes")) humanoid_episodes = std::atol(argv[i + 1]);
  }
  NodeRegistry reg;
  registerAllNodes(reg);
  const fs::path base = fs::temp_directory_path() / "skygraph-bench-sweep";
  fs::remove_all(base);
  const std::string maze = std::string(SKYGRAPH_SOURCE_DIR) + "/graphs/maze2d/dcob.json";

  // Short runs: one process, back to back, each a run directory as skygraph-run writes it.
  const double solo = backToBack(maze, short_runs, 10, base / "solo", reg);
  if (solo < 0) return 1;
  const double swept = sweep(writeSweep(base / "short", maze, short_runs, 10), base / "short" / "out", 1, reg);
  if (swept < 0) return 1;
  std::printf("short runs: %ld Maze2D runs of 10 episodes in %.2f s back to back in one process, "
              "%.2f s as a sweep with 1 job (%.0f%% as fast)\n",
              short_runs, solo, swept, 100 * solo / swept);

  // Humanoid: throughput with 1 and 2 jobs, and what the sweep adds to its runs.
  const std::string crawl =
      std::string(SKYGRAPH_SOURCE_DIR) + "/graphs/humanoid/crawl/3dof_grid_dcob.json";
  const fs::path hfile = writeSweep(base / "humanoid", crawl, humanoid_runs, humanoid_episodes);
  // The runs back to back first: what runs first pays for a cold start (files, caches).
  const double own = backToBack(crawl, humanoid_runs, humanoid_episodes, base / "humanoid-solo", reg);
  if (own < 0) return 1;
  const double one = sweep(hfile, base / "humanoid" / "jobs1", 1, reg);
  const double two = sweep(hfile, base / "humanoid" / "jobs2", 2, reg);
  if (one < 0 || two < 0) return 1;
  std::printf("humanoid: %ld runs of %ld episodes of 3-DoF-Grid DCOB in %.2f s with 1 job, %.2f s "
              "with 2 (%.2fx); back to back in one process %.2f s, so the sweep adds %.1f%%\n",
              humanoid_runs, humanoid_episodes, one, two, one / two, own, 100 * (one - own) / own);
#ifdef SKYGRAPH_MPIRUN
  const double mpi = mpiSweep(hfile, base / "humanoid" / "mpi");
  if (mpi < 0) return 1;
  // How much of the time the two workers were running runs: what the scheduling (and mpirun's
  // start and end) leave of the ideal 2x, whatever else the machine runs.
  double busy = 0;
  for (long seed = 1; seed <= humanoid_runs; ++seed)
    busy += runTime(base / "humanoid" / "mpi" / "c" / ("seed-" + std::to_string(seed)));
  std::printf("humanoid under MPI: mpirun -n 3 (rank 0 schedules, 2 workers) in %.2f s, %.2fx the "
              "throughput of 1 job; the workers ran runs %.0f%% of that time\n",
              mpi, one / mpi, 100 * busy / (2 * mpi));
#endif
  fs::remove_all(base);
  return 0;
}
