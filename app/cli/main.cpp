// skygraph-run: the headless composition root (every node and simulator). Runs, resumes and
// validates graph files, lists node types, draws episodes.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/bus_command.h"
#include "app/cli/operator_keys.h"
#include "engine/file/graph_file.h"
#include "engine/run/runner.h"
#include "engine/sweep/sweep_report.h"
#include "engine/sweep/sweep_runner.h"
#include "engine/sweep/sweep_worker.h"
#ifdef SKYGRAPH_HAVE_MPI
#include "engine/sweep/sweep_mpi.h"
#endif
#include "engine/sweep/sweep_summary.h"
#include "nodes/register_all.h"
#include "sims/render/render_run.h"

namespace {

using namespace skygraph;

const char* kUsage =
    "usage:\n"
    "  skygraph-run run GRAPH [--episodes N] [--seed S] [--out DIR] [--set NAME=VALUE ...]\n"
    "                         [--checkpoint-every N] [--keep-checkpoints N] [--max-modules N]\n"
    "      Runs GRAPH headless and writes a run directory (default runs/<graph>-<time>):\n"
    "      graph.json, run.json, episodes.csv, events.jsonl, checkpoints/.\n"
    "  skygraph-run resume DIR [--episodes N]\n"
    "      Continues the run in DIR from its last checkpoint, up to N episodes in all.\n"
    "  skygraph-run render GRAPH [--episodes N] [--draw K,L,...] [--fps F] [--frames DIR]\n"
    "                            [--sheet-from T] [--sheet-frames K] [--seed S]\n"
    "                            [--set NAME=VALUE ...]\n"
    "      Runs N episodes (default 1) and draws the last one as PNG frames, F per simulated\n"
    "      second (default 10), plus a contact sheet DIR/sheet.png (default DIR: frames).\n"
    "      --draw draws the listed episodes instead (several: DIR/episode-K/); a seed's\n"
    "      episodes are those of 'run' with the same seed, so a good one from episodes.csv\n"
    "      can be drawn again. --sheet-from T: the sheet shows consecutive frames from\n"
    "      T seconds on instead of frames spread over the episode; --sheet-frames K: K\n"
    "      frames on the sheet (default 8, at most 30; figure 6.5: --fps 3 --sheet-from 0\n"
    "      --sheet-frames 15).\n"
    "  skygraph-run sweep FILE [--jobs N] [--out DIR] [--slurm-script | --task K]\n"
    "                          [--runs-per-task G]\n"
    "  mpirun -n K skygraph-run sweep FILE --mpi [--shared-fs] [--out DIR]\n"
    "      Runs every condition x seed of the sweep FILE (*.sweep.json) as its own run\n"
    "      directory, DIR/<condition>/seed-<s>/ (default DIR: sweeps/<file>), in N worker\n"
    "      processes (default: one per core), each handed one run at a time. The same\n"
    "      command again skips finished runs and resumes the others; DIR/status.json tells\n"
    "      how far it is. --slurm-script writes\n"
    "      DIR/sweep.sbatch, a Slurm array job of one task per G runs (default: the sweep\n"
    "      file's slurm.runs_per_task, else 1); --task K runs array task K's runs only,\n"
    "      K*G to K*G+G-1, one after another.\n"
    "      --mpi: rank 0 keeps DIR and hands the runs to ranks 1..K-1, which send each run's\n"
    "      files back at its checkpoints (no shared file system needed); --shared-fs: the\n"
    "      ranks write DIR in place.\n"
    "  skygraph-run summarize DIR\n"
    "      Per condition of the sweep in DIR: mean return per episode over seeds with its\n"
    "      95% interval, filtered as the thesis's figures are, window means and the verdict\n"
    "      of each claim; written to DIR/summary/ (CSV, JSON, Markdown).\n"
    "  skygraph-run report DIR... --out REPORT_DIR\n"
    "      The reproduction report of the sweeps in DIR...: a Markdown page per thesis figure\n"
    "      (claims in the thesis's words, our numbers and verdicts, window means, the\n"
    "      learning curves drawn by skygraph-plot from beside this program) and index.md.\n"
    "      Exit 1: a claim does not hold or a sweep is incomplete; 3: a figure is missing.\n"
    "  skygraph-run validate GRAPH [--set NAME=VALUE ...] [--max-modules N]\n"
    "      Checks GRAPH and lists every problem as file:line:column: message; a sweep file\n"
    "      (*.sweep.json) is checked with every graph it names.\n"
    "  skygraph-run nodes [--json]\n"
    "      Lists the node types with their ports and parameters.\n"
    "  skygraph-run bus scan --port PORT [--baud B] [--timeout MS] [--ids FIRST-LAST]\n"
    "  skygraph-run bus torque off --port PORT [--baud B]\n"
    "      The Dynamixel servo bus of a real robot (a USB2Dynamixel's /dev/ttyUSB0) or of\n"
    "      skygraph-busim: scan pings ids FIRST-LAST (default 0-253), MS ms each (default\n"
    "      20), and lists each one found with its position, speed, load, voltage and\n"
    "      temperature (an AX-S1 with its IR readings); torque off sends torque off to every\n"
    "      servo. B: 57600 to 1000000 (default 1000000). Both leave the torque off.\n"
    "  skygraph-run worker\n"
    "      What a sweep runs its runs in: reads runs from stdin, answers their exit codes.\n"
    "  skygraph-run --version | --help\n"
    "      --max-modules: the most modules a graph may have once composites are expanded\n"
    "      (default 1000000).\n"
    "exit codes: 0 done, 2 bad input, 3 failure while running (a write error too),\n"
    "            130 interrupted\n";

// This program's own file, which a sweep starts for each of its runs.
std::string selfPath(const char* argv0) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

int usage(const std::string& problem) {
  std::cerr << "skygraph-run: " << problem << "\n\n" << kUsage;
  return kExitBadInput;
}

// Digits only: no sign, no spaces, nothing after; strtol would take " 5" and "+5", and a cast
// would wrap 4294967296 to 0.
bool parseCount(const std::string& s, std::uint64_t max, std::uint64_t& out) {
  if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
    return false;
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v > max) return false;
  out = v;
  return true;
}

bool parseLong(const std::string& s, long min, long max, long& out) {
  std::uint64_t v = 0;
  if (!parseCount(s, static_cast<std::uint64_t>(max), v) || static_cast<long>(v) < min)
    return false;
  out = static_cast<long>(v);
  return true;
}

bool parseLong(const std::string& s, long min, long& out) {
  return parseLong(s, min, std::numeric_limits<long>::max(), out);
}

bool parseSeed(const std::string& s, std::uint64_t& out) {
  return parseCount(s, std::numeric_limits<std::uint64_t>::max(), out);
}

struct Args {
  std::vector<std::string> positional;
  std::optional<long> episodes;
  std::optional<std::uint64_t> seed;
  std::string out;
  std::vector<std::pair<std::string, std::string>> sets;
  long checkpoint_every = 0;
  long keep_checkpoints = 3;
  long max_modules = 1000000;
  bool json = false;
  double fps = 10;
  std::string frames = "frames";
  std::vector<long> draw;
  double sheet_from = -1;
  int sheet_frames = 8;
  int jobs = 0;
  long task = -1;
  long runs_per_task = 0;
  bool slurm_script = false;
  bool mpi = false;
  bool shared_fs = false;
};

// Returns an error text, or empty on success; `allowed` lists the options of the command.
std::string parseArgs(const std::vector<std::string>& a, const std::vector<std::string>& allowed,
                      Args& r) {
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string& s = a[i];
    if (s.rfind("--", 0) != 0) {
      r.positional.push_back(s);
      continue;
    }
    std::string name = s, value;
    bool has_value = false;
    if (auto eq = s.find('='); eq != std::string::npos && s.rfind("--set", 0) != 0) {
      name = s.substr(0, eq);
      value = s.substr(eq + 1);
      has_value = true;
    }
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      return "unknown option '" + escapeControl(name) + "' for this command";
    if (name == "--json") {
      r.json = true;
      continue;
    }
    if (name == "--slurm-script") {
      r.slurm_script = true;
      continue;
    }
    if (name == "--mpi" || name == "--shared-fs") {
      (name == "--mpi" ? r.mpi : r.shared_fs) = true;
      continue;
    }
    if (!has_value) {
      if (i + 1 >= a.size()) return "option " + name + " needs a value";
      value = a[++i];
    }
    long n = 0;
    if (name == "--episodes") {
      if (!parseLong(value, 1, n))
        return "--episodes needs a whole number >= 1, not '" + escapeControl(value) + "'";
      r.episodes = n;
    } else if (name == "--seed") {
      std::uint64_t seed = 0;
      if (!parseSeed(value, seed))
        return "--seed needs a whole number >= 0, not '" + escapeControl(value) + "'";
      r.seed = seed;
    } else if (name == "--task") {
      if (!parseLong(value, 0, n))
        return "--task needs a whole number >= 0, not '" + escapeControl(value) + "'";
      r.task = n;
    } else if (name == "--runs-per-task") {
      if (!parseLong(value, 1, kMaxRunsPerTask, n))
        return "--runs-per-task needs a whole number from 1 to " + std::to_string(kMaxRunsPerTask) +
               ", not '" + escapeControl(value) + "'";
      r.runs_per_task = n;
    } else if (name == "--jobs") {
      if (!parseLong(value, 1, 4096, n))
        return "--jobs needs a whole number from 1 to 4096, not '" + escapeControl(value) + "'";
      r.jobs = static_cast<int>(n);
    } else if (name == "--out") {
      if (value.empty()) return "--out needs a directory";
      r.out = value;
    } else if (name == "--checkpoint-every") {
      if (!parseLong(value, 0, n))
        return "--checkpoint-every needs a whole number >= 0, not '" + escapeControl(value) + "'";
      r.checkpoint_every = n;
    } else if (name == "--keep-checkpoints") {
      if (!parseLong(value, 1, 1000000, n))
        return "--keep-checkpoints needs a whole number from 1 to 1000000, not '" +
               escapeControl(value) + "'";
      r.keep_checkpoints = n;
    } else if (name == "--max-modules") {
      if (!parseLong(value, 1, n))
        return "--max-modules needs a whole number >= 1, not '" + escapeControl(value) + "'";
      r.max_modules = n;
    } else if (name == "--fps") {
      char* end = nullptr;
      const double f = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !(f > 0) || f > 1000)
        return "--fps needs a number in (0, 1000], not '" + escapeControl(value) + "'";
      r.fps = f;
    } else if (name == "--draw") {
      std::stringstream list(value);
      std::string item;
      while (std::getline(list, item, ',')) {
        if (!parseLong(item, 0, n))
          return "--draw needs episode numbers >= 0 separated by commas, not '" +
                 escapeControl(value) + "'";
        r.draw.push_back(n);
      }
      if (r.draw.empty()) return "--draw needs at least one episode number";
    } else if (name == "--sheet-from") {
      char* end = nullptr;
      const double t = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !(t >= 0) || !std::isfinite(t))
        return "--sheet-from needs a time in seconds >= 0, not '" + escapeControl(value) + "'";
      r.sheet_from = t;
    } else if (name == "--sheet-frames") {
      if (!parseLong(value, 1, n) || n > 30)
        return "--sheet-frames needs a number of frames from 1 to 30, not '" + escapeControl(value) + "'";
      r.sheet_frames = static_cast<int>(n);
    } else if (name == "--frames") {
      if (value.empty()) return "--frames needs a directory";
      r.frames = value;
    } else if (name == "--set") {
      const auto eq = value.find('=');
      if (eq == std::string::npos || eq == 0)
        return "--set needs NAME=VALUE, not '" + escapeControl(value) + "'";
      r.sets.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    }
  }
  return {};
}

// `run GRAPH ...` or `resume DIR ...` (`all`: the arguments after the program's name).
int runOrResume(const std::vector<std::string>& all, const NodeRegistry& registry, bool progress,
                std::ostream& out, std::ostream& err) {
  Args args;
  const std::vector<std::string> rest(all.begin() + 1, all.end());
  if (all.front() == "resume") {
    if (auto e = parseArgs(rest, {"--episodes"}, args); !e.empty()) return usage(e);
    if (args.positional.size() != 1) return usage("resume needs exactly one run DIR");
    return resumeRun(args.positional[0], args.episodes, progress, registry, out, err);
  }
  if (auto e = parseArgs(rest,
                         {"--episodes", "--seed", "--out", "--set", "--checkpoint-every",
                          "--keep-checkpoints", "--max-modules"},
                         args);
      !e.empty())
    return usage(e);
  if (args.positional.size() != 1) return usage("run needs exactly one GRAPH file");
  RunOptions o;
  o.graph_file = args.positional[0];
  o.episodes = args.episodes;
  o.seed = args.seed;
  o.out_dir = args.out;
  o.sets = args.sets;
  o.checkpoint_every = args.checkpoint_every;
  o.keep_checkpoints = static_cast<int>(args.keep_checkpoints);
  o.max_modules = args.max_modules;
  o.progress = progress;
  o.arguments = all;
  return startRun(o, registry, out, err);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty()) return usage("no command given");
  const std::string cmd = all.front();
  const std::vector<std::string> rest(all.begin() + 1, all.end());
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return kExitOk;
  }
  if (cmd == "--version") {
    std::cout << "skygraph-run " << skygraphVersion() << "\n";
    return kExitOk;
  }

  NodeRegistry registry;
  registerAllNodes(registry);
  Args args;

  if (cmd == "nodes") {
    if (auto e = parseArgs(rest, {"--json"}, args); !e.empty()) return usage(e);
    if (!args.positional.empty()) return usage("nodes takes no file");
    if (args.json)
      std::cout << registry.toJson().dump(2) << "\n";
    else
      std::cout << registry.toText();
    return kExitOk;
  }
  if (cmd == "validate") {
    if (auto e = parseArgs(rest, {"--set", "--max-modules"}, args); !e.empty()) return usage(e);
    if (args.positional.size() != 1) return usage("validate needs exactly one GRAPH file");
    if (const std::string& f = args.positional[0];
        f.size() > 11 && f.compare(f.size() - 11, 11, ".sweep.json") == 0) {
      Sweep sweep;
      if (Problems p = readSweepFile(f, registry, sweep); !p.empty()) {
        std::cerr << formatProblems(p);
        return kExitBadInput;
      }
      std::cout << f << ": ok (" << sweep.conditions.size() << " conditions x "
                << sweep.seeds.size() << " seeds, " << sweep.episodes << " episodes, "
                << sweep.claims.size() << " claims)\n";
      return kExitOk;
    }
    LoadOptions lo;
    lo.sets = args.sets;
    lo.max_modules = args.max_modules;
    LoadResult r = loadGraphFile(args.positional[0], registry, lo);
    if (!r.ok()) {
      std::cerr << formatProblems(r.problems);
      std::cerr << r.problems.size() << (r.problems.size() == 1 ? " problem" : " problems")
                << " in " << args.positional[0] << "\n";
      return kExitBadInput;
    }
    std::cout << args.positional[0] << ": ok (" << r.graph->modules().size() << " modules, "
              << r.graph->links().size() << " links)\n";
    return kExitOk;
  }
  if (cmd == "run" || cmd == "resume") {
    installInterruptHandlers();
    const OperatorKeys keys(std::cerr);  // a robot on a port: e ends the episode, x stops
    return runOrResume(all, registry, isatty(STDOUT_FILENO), std::cout, std::cerr);
  }
  if (cmd == "worker") {
    if (!rest.empty()) return usage("worker takes no arguments");
    // The runs of a sweep (engine/sweep/sweep_worker.h), handed over stdin one at a time.
    installInterruptHandlers();
    return serveSweepWorker(STDIN_FILENO, STDOUT_FILENO,
                            [&](const std::vector<std::string>& a, std::ostream& out,
                                std::ostream& err) {
                              const int code = runOrResume(a, registry, false, out, err);
                              clearInterrupt();
                              return code;
                            });
  }
  if (cmd == "render") {
    const std::vector<std::string> options = {"--episodes", "--draw", "--fps", "--frames",
                                              "--sheet-from", "--sheet-frames", "--seed", "--set"};
    if (auto e = parseArgs(rest, options, args); !e.empty())
      return usage(e);
    if (args.positional.size() != 1) return usage("render needs exactly one GRAPH file");
    render::RenderOptions o;
    o.graph_file = args.positional[0];
    o.draw = args.draw;
    // Without --episodes, the run lasts up to the last episode to draw.
    o.episodes = args.episodes.value_or(
        args.draw.empty() ? 1 : *std::max_element(args.draw.begin(), args.draw.end()) + 1);
    o.fps = args.fps;
    o.sheet_from = args.sheet_from;
    o.sheet_frames = args.sheet_frames;
    o.frames_dir = args.frames;
    o.seed = args.seed.value_or(1);
    o.sets = args.sets;
    return render::renderRun(o, registry, std::cout, std::cerr);
  }
  if (cmd == "sweep") {
    if (auto e = parseArgs(rest, {"--jobs", "--out", "--task", "--slurm-script", "--runs-per-task",
                                  "--mpi", "--shared-fs"},
                           args);
        !e.empty())
      return usage(e);
    if (args.positional.size() != 1) return usage("sweep needs exactly one sweep FILE");
    if (args.slurm_script && args.task >= 0)
      return usage("--slurm-script writes the script; --task runs one of its array tasks: not both");
    if (args.runs_per_task > 0 && !args.slurm_script && args.task < 0)
      return usage("--runs-per-task groups runs into Slurm array tasks: give it with "
                   "--slurm-script or --task");
    if (args.shared_fs && !args.mpi) return usage("--shared-fs goes with --mpi");
    if (args.mpi && (args.jobs > 0 || args.task >= 0 || args.slurm_script ||
                     args.runs_per_task > 0))
      return usage("--mpi runs one run per MPI rank: it takes no --jobs, --task, --slurm-script "
                   "or --runs-per-task");
    if (args.mpi) {
#ifdef SKYGRAPH_HAVE_MPI
      SweepOptions o;
      o.out_dir = args.out;
      // No progress line: mpirun gives every rank a terminal, also in a batch job's log.
      return runMpiSweep(args.positional[0], registry, o, args.shared_fs, std::cout, std::cerr);
#else
      std::cerr << "error: --mpi: this skygraph-run was built without MPI; install Open MPI "
                   "(Debian: openmpi-bin libopenmpi-dev) and rebuild with cmake "
                   "-DSKYGRAPH_MPI=ON\n";
      return kExitBadInput;
#endif
    }
    Sweep sweep;
    if (Problems p = readSweepFile(args.positional[0], registry, sweep); !p.empty()) {
      std::cerr << formatProblems(p);
      return kExitBadInput;
    }
    SweepOptions o;
    o.out_dir = args.out;
    o.jobs = args.jobs;
    o.run_binary = selfPath(argv[0]);
    o.progress = isatty(STDOUT_FILENO) && args.task < 0;
    o.task = args.task;
    o.runs_per_task = args.runs_per_task;
    if (args.slurm_script) return writeSlurmScript(args.positional[0], sweep, o, std::cout, std::cerr);
    return runSweep(args.positional[0], sweep, o, std::cout, std::cerr);
  }
  if (cmd == "summarize") {
    if (auto e = parseArgs(rest, {}, args); !e.empty()) return usage(e);
    if (args.positional.size() != 1) return usage("summarize needs exactly one sweep DIR");
    return summarizeSweep(args.positional[0], std::cout, std::cerr);
  }
  if (cmd == "bus") {
    BusArgs b;
    if (auto e = parseBusArgs(rest, b); !e.empty()) return usage(e);
    return runBus(b, std::cout, std::cerr);
  }
  if (cmd == "report") {
    if (auto e = parseArgs(rest, {"--out"}, args); !e.empty()) return usage(e);
    if (args.positional.empty()) return usage("report needs at least one sweep DIR");
    if (args.out.empty()) return usage("report needs --out REPORT_DIR");
    ReportOptions o;
    o.sweep_dirs.assign(args.positional.begin(), args.positional.end());
    o.out_dir = args.out;
    // skygraph-plot is built with the app into the same folder; skygraph-run has no Qt.
    o.plot_binary = std::filesystem::path(selfPath(argv[0])).parent_path() / "skygraph-plot";
    return writeSweepReport(o, std::cout, std::cerr);
  }
  return usage("unknown command '" + escapeControl(cmd) + "'");
}
