#include "engine/sweep/sweep_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "engine/file/input_file.h"
#include "engine/run/atomic_file.h"
#include "engine/run/scoped_signals.h"
#include "engine/run/runner.h"
#include "engine/sweep/slurm_time.h"
#include "engine/sweep/sweep_directory.h"
#include "engine/sweep/sweep_worker.h"

namespace skygraph {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_stop{0};
void onSignal(int) { g_stop.fetch_add(1); }

long runsPerTask(const Sweep& s, const SweepOptions& o) {
  return o.runs_per_task > 0 ? o.runs_per_task : s.slurm_runs_per_task;
}

struct Run {
  const SweepCondition* condition = nullptr;
  std::uint64_t seed = 0;
  fs::path dir;
};

std::vector<std::string> arguments(const Run& r, const Sweep& s) {
  if (fs::exists(r.dir / "run.json") && newestCheckpoint(r.dir) >= 0)
    return {"resume", r.dir.string(), "--episodes", std::to_string(s.episodes)};
  return newRunArguments(s, *r.condition, r.seed, r.dir);
}

std::string readLog(const fs::path& log) {
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

void requestSweepStop() { onSignal(SIGINT); }

namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

int writeSlurmScript(const fs::path& file, const Sweep& s, const SweepOptions& o,
                     std::ostream& out, std::ostream& err) {
  const fs::path dir = fs::absolute(sweepDirectory(file, o.out_dir));
  std::string error;
  const int lock = takeSweepDirectory(dir, file, s, false, error);
  if (lock < 0) {
    err << "error: " << escapeControl(error) << "\n";
    return 2;
  }
  ::close(lock);
  const long runs = static_cast<long>(s.conditions.size() * s.seeds.size());
  // A task runs its runs in turn, so it asks for the time of as many runs as the fullest task has.
  const long per_task = std::min(runsPerTask(s, o), runs);
  const long tasks = (runs + per_task - 1) / per_task;
  std::string name;
  for (char c : s.name) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  std::ostringstream sh;
  sh << "#!/bin/bash\n"
     << "#SBATCH --job-name=" << name.substr(0, 40) << "\n"
     << "#SBATCH --array=0-" << tasks - 1 << "\n"
     << "#SBATCH --ntasks=1\n"
     << "#SBATCH --cpus-per-task=1\n"
     << "#SBATCH --time=" << formatSlurmTime(s.slurm_time_s * per_task) << "\n"
     << "#SBATCH --mem=" << s.slurm_memory << "\n"
     << "#SBATCH --output=" << (dir / "slurm-%A_%a.out").string() << "\n"
     << "# " << s.name << ": " << runs << " runs (" << s.conditions.size() << " conditions x "
     << s.seeds.size() << " seeds), " << per_task << " per array task (" << tasks
     << " tasks), written by skygraph-run sweep --slurm-script.\n"
     << "# Array task K runs runs K*" << per_task << " to K*" << per_task << "+" << per_task - 1
     << (runs % per_task ? " (the last task the " + std::to_string(runs % per_task) + " left)" : "")
     << " one after another, so --time is the sweep file's time per run ("
     << formatSlurmTime(s.slurm_time_s) << ") x " << per_task << ".\n"
     << "# Submit it as it is: sbatch " << (dir / "sweep.sbatch").string() << "\n"
     << "# A task that ran out of time resumes from its newest checkpoint when the script is\n"
     << "# submitted again; finished runs are skipped. Then: skygraph-run summarize "
     << dir.string() << "\n"
     << "exec " << quoted(fs::absolute(o.run_binary).string()) << " sweep "
     << quoted(fs::absolute(file).string()) << " --out " << quoted(dir.string())
     << " --runs-per-task " << per_task
     << " --task \"${SLURM_ARRAY_TASK_ID:?this script is a Slurm array job: submit it with "
        "sbatch}\"\n";
  if (const std::string e = writeFileAtomically(dir / "sweep.sbatch", sh.str()); !e.empty()) {
    err << "error: " << escapeControl(e) << "\n";
    return 3;
  }
  ::chmod((dir / "sweep.sbatch").c_str(), 0755);
  out << "wrote " << (dir / "sweep.sbatch").string() << ": " << tasks << " array tasks of "
      << per_task << (per_task == 1 ? " run" : " runs") << "; submit it with sbatch\n";
  return 0;
}

int runSweep(const fs::path& file, const Sweep& s, const SweepOptions& o, std::ostream& out,
             std::ostream& err) {
  const fs::path dir = sweepDirectory(file, o.out_dir);
  const long runs = static_cast<long>(s.conditions.size() * s.seeds.size());
  const long per_task = runsPerTask(s, o);
  const long tasks = (runs + per_task - 1) / per_task;
  if (o.task >= tasks) {
    err << "error: --task " << o.task << ": the sweep's array tasks are 0-" << tasks - 1 << " ("
        << runs << " runs, " << per_task << " per task)\n";
    return 2;
  }
  // The task's runs: [first, end) in the order conditions x seeds.
  const long first = o.task >= 0 ? o.task * per_task : 0;
  const long end = o.task >= 0 ? std::min(first + per_task, runs) : runs;
  std::string error;
  const int lock = takeSweepDirectory(dir, file, s, o.task >= 0, error);
  if (lock < 0) {
    err << "error: " << escapeControl(error) << "\n";
    return 2;
  }
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }
  } unlock{lock};

  std::vector<Run> pending;
  size_t total = 0, done = 0;
  long index = -1;
  for (const SweepCondition& c : s.conditions)
    for (std::uint64_t seed : s.seeds) {
      if (++index < first || index >= end) continue;
      Run r{&c, seed, runPath(dir, c, seed)};
      ++total;
      if (newestCheckpoint(r.dir) >= s.episodes) {
        ++done;
        continue;
      }
      std::error_code ec;
      fs::create_directories(r.dir.parent_path(), ec);
      pending.push_back(std::move(r));
    }
  // An array task has one CPU (the script's --cpus-per-task): its runs go in turn.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = o.jobs > 0 ? o.jobs : o.task >= 0 ? 1 : cores;
  out << "sweep '" << escapeControl(s.name) << "': " << total << " runs (" << s.conditions.size()
      << " conditions x " << s.seeds.size() << " seeds, " << s.episodes << " episodes each), "
      << done << " done already, " << jobs << " at a time, in " << dir.string() << "\n";
  if (o.task >= 0)
    out << "array task " << o.task << " of " << tasks << ": runs " << first << "-" << end - 1
        << " of 0-" << runs - 1 << "\n";

  g_stop.store(0);
  ScopedSignals stop_signals(onSignal, {SIGINT, SIGTERM});
  // A worker that died is found by its pipe's end, not by a write that kills the sweep.
  ScopedSignals no_sigpipe(SIG_IGN, {SIGPIPE});

  std::vector<Run> running;
  Json failures = Json::array();
  bool forwarded = false;
  size_t next = 0;
  SweepStatus status(s, dir, total, done, o.task < 0, o.progress);
  auto report = [&](bool final) {
    long now_done = static_cast<long>(done) * s.episodes;
    for (const Run& r : running) now_done += rowsWritten(r.dir);
    status.report(done, running.size(), failures.size(), now_done, final, out);
  };

  // Runs go to `jobs` workers, one run each at a time; a worker starts when it gets its first.
  std::vector<SweepWorker> workers(static_cast<size_t>(jobs));
  std::vector<size_t> slot(workers.size());  // which of `running` each busy worker runs
  auto busy = [&] {
    return std::any_of(workers.begin(), workers.end(), [](const SweepWorker& w) { return w.busy; });
  };
  while (next < pending.size() || busy()) {
    const bool stopping = g_stop.load() > 0;
    for (size_t i = 0; !stopping && i < workers.size() && next < pending.size(); ++i) {
      SweepWorker& w = workers[i];
      if (w.busy) continue;
      std::string why;
      if (w.pid() <= 0 && !w.start(o.run_binary, why)) {
        err << "error: " << why << "\n";
        g_stop.store(1);
        break;
      }
      const Run& r = pending[next++];
      if (!w.give(arguments(r, s), r.dir.string() + ".log")) {
        // It died idle; the run goes back for a new worker.
        w.stop();
        --next;
        continue;
      }
      running.push_back(r);
      slot[i] = running.size() - 1;
    }
    if (stopping && !forwarded) {
      // Each run stops after its current episode with a checkpoint, as on Ctrl-C.
      for (const SweepWorker& w : workers)
        if (w.busy) w.interrupt();
      forwarded = true;
    }
    if (stopping && !busy()) break;
    std::vector<pollfd> fds;
    std::vector<size_t> of;
    for (size_t i = 0; i < workers.size(); ++i)
      if (workers[i].busy) {
        fds.push_back({workers[i].answerFd(), POLLIN, 0});
        of.push_back(i);
      }
    // Answers wake the loop at once; the status is written about once a second meanwhile.
    poll(fds.data(), fds.size(), 1000);
    if (status.due()) report(false);
    std::vector<size_t> finished;  // indices into `running`, removed below
    for (size_t k = 0; k < fds.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      SweepWorker& w = workers[of[k]];
      int code = 0, wstatus = 0;
      bool dead = false;
      if (!w.readAnswer(code, dead, wstatus) && !dead) continue;
      const Run& r = running[slot[of[k]]];
      finished.push_back(slot[of[k]]);
      if (!dead && code == 0) {
        ++done;
        continue;
      }
      // Stopped at a checkpoint; the next sweep resumes it.
      if (!dead && code == 130 && forwarded) continue;
      std::string why;
      if (dead)
        why = WIFSIGNALED(wstatus) ? "killed by signal " + std::to_string(WTERMSIG(wstatus))
                                   : "its process ended (exit " +
                                         std::to_string(WEXITSTATUS(wstatus)) + ") during the run";
      else
        why = "exit " + std::to_string(code) + ": " + lastErrorLine(readLog(r.dir.string() + ".log"));
      failures.push_back({{"condition", r.condition->id}, {"seed", r.seed}, {"error", why},
                          {"log", r.dir.string() + ".log"}});
      err << (o.progress ? "\n" : "") << "run " << r.condition->id << " seed " << r.seed
          << " failed (" << escapeControl(why) << "); the other runs go on\n";
    }
    // Forget the finished runs, keeping each busy worker's index into `running` right.
    std::sort(finished.rbegin(), finished.rend());
    for (size_t f : finished) {
      running.erase(running.begin() + static_cast<long>(f));
      for (size_t i = 0; i < workers.size(); ++i)
        if (workers[i].busy && slot[i] > f) --slot[i];
    }
  }
  for (SweepWorker& w : workers) w.stop();
  stop_signals.reset();
  no_sigpipe.reset();
  report(true);
  if (o.task < 0) writeFileAtomically(dir / "failures.json", failures.dump(2) + "\n");
  if (g_stop.load() > 0) {
    err << "interrupted: " << done << " of " << total
        << " runs done; every run stopped at a checkpoint. Continue with the same command.\n";
    return 130;
  }
  if (!failures.empty()) {
    err << failures.size() << " of " << total << " runs failed (listed in "
        << (dir / "failures.json").string() << "); run the same command again to retry them\n";
    return 3;
  }
  out << "done: " << total << " runs in " << dir.string() << "\n";
  return 0;
}

}  // namespace skygraph
