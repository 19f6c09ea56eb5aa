#include "engine/sweep/sweep_runner.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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
#include "engine/run/runner.h"
#include "engine/sweep/sweep_directory.h"

namespace skygraph {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_stop{0};
void onSignal(int) { g_stop.fetch_add(1); }

struct Run {
  const SweepCondition* condition = nullptr;
  std::uint64_t seed = 0;
  fs::path dir;
  pid_t pid = -1;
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

// The run's own process, its stderr appended to `log` (many runs at once would mix on the
// terminal).
pid_t spawn(const fs::path& binary, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {"skygraph-run"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int null = ::open("/dev/null", O_RDWR);
  const int err = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (null >= 0) {
    dup2(null, 0);
    dup2(null, 1);
  }
  if (err >= 0) dup2(err, 2);
  execv(binary.c_str(), argv.data());
  const char msg[] = "error: cannot start skygraph-run\n";
  (void)!write(2, msg, sizeof msg - 1);
  _exit(127);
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
  const size_t runs = s.conditions.size() * s.seeds.size();
  std::string name;
  for (char c : s.name) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  std::ostringstream sh;
  sh << "#!/bin/bash\n"
     << "#SBATCH --job-name=" << name.substr(0, 40) << "\n"
     << "#SBATCH --array=0-" << runs - 1 << "\n"
     << "#SBATCH --ntasks=1\n"
     << "#SBATCH --cpus-per-task=1\n"
     << "#SBATCH --time=" << s.slurm_time << "\n"
     << "#SBATCH --mem=" << s.slurm_memory << "\n"
     << "#SBATCH --output=" << (dir / "slurm-%A_%a.out").string() << "\n"
     << "# " << s.name << ": " << runs << " runs (" << s.conditions.size() << " conditions x "
     << s.seeds.size() << " seeds), one array task each, written by skygraph-run sweep "
     << "--slurm-script.\n"
     << "# Submit it as it is: sbatch " << (dir / "sweep.sbatch").string() << "\n"
     << "# A task that ran out of time resumes from its newest checkpoint when the script is\n"
     << "# submitted again; finished runs are skipped. Then: skygraph-run summarize "
     << dir.string() << "\n"
     << "exec " << quoted(fs::absolute(o.run_binary).string()) << " sweep "
     << quoted(fs::absolute(file).string()) << " --out " << quoted(dir.string())
     << " --task \"${SLURM_ARRAY_TASK_ID:?this script is a Slurm array job: submit it with "
        "sbatch}\"\n";
  if (const std::string e = writeFileAtomically(dir / "sweep.sbatch", sh.str()); !e.empty()) {
    err << "error: " << escapeControl(e) << "\n";
    return 3;
  }
  ::chmod((dir / "sweep.sbatch").c_str(), 0755);
  out << "wrote " << (dir / "sweep.sbatch").string() << ": " << runs
      << " array tasks; submit it with sbatch\n";
  return 0;
}

int runSweep(const fs::path& file, const Sweep& s, const SweepOptions& o, std::ostream& out,
             std::ostream& err) {
  const fs::path dir = sweepDirectory(file, o.out_dir);
  const long runs = static_cast<long>(s.conditions.size() * s.seeds.size());
  if (o.task >= runs) {
    err << "error: --task " << o.task << ": the sweep has runs 0-" << runs - 1 << "\n";
    return 2;
  }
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
      if (o.task >= 0 && ++index != o.task) continue;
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
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  out << "sweep '" << escapeControl(s.name) << "': " << total << " runs (" << s.conditions.size()
      << " conditions x " << s.seeds.size() << " seeds, " << s.episodes << " episodes each), "
      << done << " done already, " << jobs << " at a time, in " << dir.string() << "\n";

  g_stop.store(0);
  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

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

  while (next < pending.size() || !running.empty()) {
    const bool stopping = g_stop.load() > 0;
    while (!stopping && running.size() < static_cast<size_t>(jobs) && next < pending.size()) {
      Run r = pending[next++];
      r.pid = spawn(o.run_binary, arguments(r, s), r.dir.string() + ".log");
      if (r.pid < 0) {
        err << "error: cannot start a process: " << std::strerror(errno) << "\n";
        g_stop.store(1);
        break;
      }
      running.push_back(std::move(r));
    }
    if (stopping && !forwarded) {
      // Each run stops after its current episode with a checkpoint, as on Ctrl-C.
      for (const Run& r : running) kill(r.pid, SIGINT);
      forwarded = true;
    }
    if (stopping && running.empty()) break;
    int wstatus = 0;
    const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
    if (pid <= 0) {
      if (status.due()) report(false);
      // Short: a run of a few milliseconds must not wait long for the next to start.
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    auto it = std::find_if(running.begin(), running.end(), [&](const Run& r) { return r.pid == pid; });
    if (it == running.end()) continue;
    const Run r = *it;
    running.erase(it);
    const int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
    if (code == 0) {
      ++done;
      continue;
    }
    if (code == 130 && forwarded) continue;  // stopped at a checkpoint; the next sweep resumes it
    const std::string why = WIFSIGNALED(wstatus)
                                ? "killed by signal " + std::to_string(WTERMSIG(wstatus))
                                : "exit " + std::to_string(code) + ": " +
                                      lastErrorLine(readLog(r.dir.string() + ".log"));
    failures.push_back({{"condition", r.condition->id}, {"seed", r.seed}, {"error", why},
                        {"log", r.dir.string() + ".log"}});
    err << (o.progress ? "\n" : "") << "run " << r.condition->id << " seed " << r.seed
        << " failed (" << escapeControl(why) << "); the other runs go on\n";
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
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
