#include "engine/sweep/sweep_mpi.h"

#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "engine/run/atomic_file.h"
#include "engine/run/scoped_signals.h"
#include "engine/run/checkpoint.h"
#include "engine/run/runner.h"
#include "engine/sweep/run_transfer.h"
#include "engine/sweep/sweep_directory.h"

namespace skygraph {

namespace fs = std::filesystem;

namespace {

// Worker to rank 0: kReady (once, with the sweep it read), kSync (a run's files at a
// checkpoint), kDone (a run's end, its files and stderr). Rank 0 to a worker: kTask (a run,
// with its files to resume from), kStop (no more runs).
enum Tag : int { kReady = 1, kTask = 2, kStop = 3, kSync = 4, kDone = 5 };

std::atomic<int> g_stop{0};

// What rank 0 says on the first SIGINT/SIGTERM, kept ready and written by the handler itself:
// a rank killed in the middle of a message can leave rank 0 in a receive that never returns
// (mpirun then kills it a second later), and the user still learns which runs were where.
// Two fixed buffers, the one not shown rewritten, then shown.
constexpr size_t kStopTextBytes = 1 << 16;
char g_stop_text[2][kStopTextBytes];
std::atomic<size_t> g_stop_length[2];
std::atomic<int> g_stop_shown{-1};

void setStopText(const std::string& text) {
  const int next = g_stop_shown.load() == 0 ? 1 : 0;
  const size_t n = std::min(text.size(), kStopTextBytes);
  std::memcpy(g_stop_text[next], text.data(), n);
  g_stop_text[next][n - 1] = '\n';  // cut or not, a whole line
  g_stop_length[next].store(n);
  g_stop_shown.store(next);
}

void onStop(int) {
  if (g_stop.fetch_add(1) != 0) return;
  const int shown = g_stop_shown.load();
  if (shown >= 0) (void)!::write(2, g_stop_text[shown], g_stop_length[shown].load());
}

struct Message {
  int source = -1;
  int tag = 0;
  Json head;
  RunFiles files;
};

std::string tooLarge(size_t bytes) {
  return bytes > static_cast<size_t>(INT_MAX)
             ? "the run's files take " + std::to_string(bytes >> 20) +
                   " MB, more than one MPI message holds (2 GB); run with --shared-fs"
             : std::string();
}

std::string send(int to, Tag tag, const Json& head, const RunFiles& files = {}) {
  const std::string bytes = packMessage(head, files);
  if (std::string e = tooLarge(bytes.size()); !e.empty()) return e;
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
  return {};
}

// A worker's checkpoint message on its way while the run goes on: rank 0 writes each message's
// files with fsyncs (milliseconds each), and a blocking send would hold the run until rank 0
// has received it. One at a time: the next checkpoint waits for the one before.
class InFlight {
 public:
  ~InFlight() { wait(); }
  void wait() {
    if (request_ != MPI_REQUEST_NULL) MPI_Wait(&request_, MPI_STATUS_IGNORE);
  }
  std::string send(int to, Tag tag, const Json& head, const RunFiles& files) {
    wait();
    bytes_ = packMessage(head, files);
    if (std::string e = tooLarge(bytes_.size()); !e.empty()) return e;
    MPI_Isend(bytes_.data(), static_cast<int>(bytes_.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD,
              &request_);
    return {};
  }

 private:
  std::string bytes_;  // MPI reads it until the request completes
  MPI_Request request_ = MPI_REQUEST_NULL;
};

// A message from `from` if one is there. Polled, with a pause between polls: a blocking
// receive spins on a core the runs need (Open MPI busy-waits).
bool poll(int from, Message& m, std::string& error) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::string bytes(static_cast<size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  m.source = st.MPI_SOURCE;
  m.tag = st.MPI_TAG;
  error = unpackMessage(bytes, m.head, m.files);
  return true;
}

// The sleep between polls: 1 ms after a message (a run of milliseconds must not wait long for the
// next), growing to 10 ms once nothing has come for a second, so that a rank that waits takes
// nothing from the runs beside it.
class Backoff {
 public:
  void reset() { idle_ = 0; }
  void pause() {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(10, 1 + idle_ / 100)));
    ++idle_;
  }

 private:
  int idle_ = 0;
};

std::string processorName() {
  char name[MPI_MAX_PROCESSOR_NAME];
  int len = 0;
  MPI_Get_processor_name(name, &len);
  return std::string(name, static_cast<size_t>(len));
}

std::string planDigest(const Sweep& s) { return std::to_string(fnv1a64(sweepPlan(s).dump())); }

struct Worker {
  const Sweep& sweep;
  const NodeRegistry& registry;
  fs::path scratch;  // private to this rank: the run directories of runs without --shared-fs

  // Runs the task's run and sends rank 0 its end.
  void run(const Message& task) {
    const long index = task.head.at("run").get<long>();
    const SweepCondition& c = sweep.conditions.at(static_cast<size_t>(index) / sweep.seeds.size());
    const std::uint64_t seed = sweep.seeds.at(static_cast<size_t>(index) % sweep.seeds.size());
    const bool shared = task.head.at("shared_fs").get<bool>();
    const bool resume = task.head.at("resume").get<bool>();
    const fs::path target = task.head.at("dir").get<std::string>();
    const fs::path dir = shared ? target : scratch / "run";
    std::error_code ec;
    if (!shared) {
      fs::remove_all(scratch, ec);
      fs::create_directories(scratch, ec);
    }
    RunFileTracker tracker(dir);
    std::string error;
    if (!shared && resume) {
      error = applyRunFiles(dir, task.files);
      tracker.markSent();
    }
    const Json head = {{"run", index}};
    // At each checkpoint: rank 0 then holds the run as far as the checkpoint goes.
    InFlight in_flight;
    auto sync = [&](long) {
      if (shared || !error.empty()) return;
      RunFiles changed;
      error = tracker.changes(changed);
      if (error.empty()) error = in_flight.send(0, kSync, head, changed);
    };
    std::ostringstream out, log;
    int code = kExitRunFailed;
    if (!error.empty()) {
      log << "error: " << escapeControl(error) << "\n";
    } else if (resume) {
      code = resumeRun(dir, sweep.episodes, false, registry, out, log, sync);
    } else {
      RunOptions o;
      o.graph_file = c.graph;
      o.episodes = sweep.episodes;
      o.seed = seed;
      o.out_dir = dir;
      o.sets = c.sets;
      o.checkpoint_every = sweep.checkpoint_every;
      o.arguments = newRunArguments(sweep, c, seed, target);  // as the local sweep records it
      o.on_checkpoint = sync;
      code = startRun(o, registry, out, log);
    }
    in_flight.wait();
    RunFiles files;
    if (!shared && error.empty()) error = tracker.changes(files);
    if (!error.empty()) {
      log << "error: rank " << rankName() << ": " << escapeControl(error) << "\n";
      code = kExitRunFailed;
    }
    // The log names the run directory as rank 0 holds it, not the scratch folder.
    std::string text = log.str();
    for (size_t at = 0; !shared && (at = text.find(dir.string(), at)) != std::string::npos;
         at += target.string().size())
      text.replace(at, dir.string().size(), target.string());
    Json done = {{"run", index}, {"code", code}, {"log", text}};
    if (std::string e = send(0, kDone, done, files); !e.empty()) {
      done["code"] = kExitRunFailed;
      done["log"] = text + "error: rank " + rankName() + ": " + e + "\n";
      send(0, kDone, done);
    }
    if (!shared) fs::remove_all(scratch, ec);
  }

  static std::string rankName() {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return std::to_string(rank) + " (" + processorName() + ")";
  }
};

// Scratch folders of this host's workers that were killed (SIGKILL leaves them behind): their
// process is gone. A folder whose pid is taken again stays; it is only disk space.
void removeDeadScratch(const fs::path& tmp, const std::string& prefix) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(tmp, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH)
      fs::remove_all(e.path(), ec);
  }
}

int work(const fs::path& file, const NodeRegistry& registry) {
  Sweep s;
  Json ready = {{"host", processorName()}};
  const Problems problems = readSweepFile(file, registry, s);
  if (!problems.empty())
    ready["error"] = formatProblems(problems);
  else
    ready["plan"] = planDigest(s);
  send(0, kReady, ready);
  // mpirun's SIGTERM (Ctrl-C, or a rank that ended) stops the run after its episode, with a
  // checkpoint that goes to rank 0.
  installInterruptHandlers();
  const std::string prefix = "skygraph-sweep-" + processorName() + "-";
  std::error_code ec;
  removeDeadScratch(fs::temp_directory_path(ec), prefix);
  Worker w{s, registry, fs::temp_directory_path(ec) / (prefix + std::to_string(::getpid()))};
  Backoff backoff;
  while (true) {
    Message m;
    std::string error;
    while (!poll(0, m, error)) backoff.pause();
    backoff.reset();
    if (m.tag == kStop || !error.empty()) break;
    if (m.tag == kTask && problems.empty()) w.run(m);
  }
  fs::remove_all(w.scratch, ec);
  return problems.empty() ? 0 : kExitBadInput;
}

struct Run {
  const SweepCondition* condition = nullptr;
  std::uint64_t seed = 0;
  fs::path dir;
  std::string write_error;  // rank 0 could not write the files a worker sent
};

struct Rank {
  bool ready = false;
  long run = -1;  // the run it has, or -1
  std::string host;
  std::string name(int rank) const { return "rank " + std::to_string(rank) + " (" + host + ")"; }
};

// Made even when empty, as the local sweep's are.
void appendLog(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::app | std::ios::binary) << text;
}

int schedule(int size, const fs::path& file, const NodeRegistry& registry, const SweepOptions& o,
             bool shared_fs, std::ostream& out, std::ostream& err) {
  std::vector<Rank> ranks(static_cast<size_t>(size));
  // Every worker waits for kStop: whatever ends the sweep, they are told.
  auto stopWorkers = [&] {
    for (int r = 1; r < size; ++r) send(r, kStop, Json::object());
  };
  Sweep s;
  if (Problems p = readSweepFile(file, registry, s); !p.empty()) {
    err << formatProblems(p);
    stopWorkers();
    return kExitBadInput;
  }
  const fs::path dir =
      shared_fs ? fs::absolute(sweepDirectory(file, o.out_dir)) : sweepDirectory(file, o.out_dir);
  std::string error;
  const int lock = takeSweepDirectory(dir, file, s, false, error);
  if (lock < 0) {
    err << "error: " << escapeControl(error) << "\n";
    stopWorkers();
    return kExitBadInput;
  }
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }
  } unlock{lock};

  std::vector<Run> runs;
  std::deque<long> pending;
  size_t done = 0;
  for (const SweepCondition& c : s.conditions)
    for (std::uint64_t seed : s.seeds) {
      Run r{&c, seed, runPath(dir, c, seed), {}};
      std::error_code ec;
      fs::create_directories(r.dir.parent_path(), ec);
      if (newestCheckpoint(r.dir) >= s.episodes)
        ++done;
      else
        pending.push_back(static_cast<long>(runs.size()));
      runs.push_back(std::move(r));
    }
  out << "sweep '" << escapeControl(s.name) << "': " << runs.size() << " runs ("
      << s.conditions.size() << " conditions x " << s.seeds.size() << " seeds, " << s.episodes
      << " episodes each), " << done << " done already, " << size - 1
      << " at a time (MPI ranks 1-" << size - 1 << "; rank 0 schedules), in " << dir.string()
      << "\n";

  g_stop.store(0);
  ScopedSignals stop_signals(onStop, {SIGINT, SIGTERM});

  Json failures = Json::array();
  size_t busy = 0;
  SweepStatus status(s, dir, runs.size(), done, true, o.progress);
  auto report = [&](bool final) {
    long now_done = static_cast<long>(done) * s.episodes;
    for (const Rank& r : ranks)
      if (r.run >= 0) now_done += rowsWritten(runs[static_cast<size_t>(r.run)].dir);
    status.report(done, busy, failures.size(), now_done, final, out);
  };
  auto fail = [&](const Run& r, const std::string& where, const std::string& why) {
    failures.push_back({{"condition", r.condition->id}, {"seed", r.seed}, {"error", why},
                        {"rank", where}, {"log", r.dir.string() + ".log"}});
    err << (o.progress ? "\n" : "") << "run " << r.condition->id << " seed " << r.seed
        << " failed on " << where << " (" << escapeControl(why) << "); the other runs go on\n";
  };
  // Rank 0 may be killed before the runs report (mpirun kills every rank a second after its
  // SIGTERM): what it would say is kept ready for the signal handler.
  auto updateStopText = [&] {
    std::string text = "stopping (SIGINT/SIGTERM: Ctrl-C to mpirun, or mpirun ending the job "
                       "because a rank ended): no run starts";
    for (size_t r = 1; r < ranks.size(); ++r)
      if (ranks[r].run >= 0) {
        const Run& run = runs[static_cast<size_t>(ranks[r].run)];
        text += "; " + run.condition->id + " seed " + std::to_string(run.seed) +
                " was running on " + ranks[r].name(static_cast<int>(r)) +
                ", kept up to its checkpoint of episode " +
                std::to_string(std::max(0L, newestCheckpoint(run.dir)));
      }
    text += ". Finished runs and every run's newest checkpoint stay in " + dir.string() +
            "; the same command continues the sweep.\n";
    setStopText(escapeControl(text.substr(0, text.size() - 1)) + "\n");
  };
  updateStopText();

  bool announced = false;
  Backoff backoff;
  while (true) {
    const bool stopping = g_stop.load() > 0;
    if (stopping && !announced) {  // the handler has said so
      announced = true;
      report(false);
      writeFileAtomically(dir / "failures.json", failures.dump(2) + "\n");
    }
    for (size_t r = 1; !stopping && r < ranks.size() && !pending.empty(); ++r) {
      if (!ranks[r].ready || ranks[r].run >= 0) continue;
      const long index = pending.front();
      pending.pop_front();
      Run& run = runs[static_cast<size_t>(index)];
      const bool resume = fs::exists(run.dir / "run.json") && newestCheckpoint(run.dir) >= 0;
      RunFiles files;
      std::string e;
      if (!shared_fs && resume) e = readRunFiles(run.dir, files);
      if (e.empty())
        e = send(static_cast<int>(r), kTask,
                 {{"run", index}, {"dir", run.dir.string()}, {"resume", resume},
                  {"shared_fs", shared_fs}},
                 files);
      if (!e.empty()) {
        fail(run, "rank 0", e);
        continue;
      }
      run.write_error.clear();
      ranks[r].run = index;
      ++busy;
      updateStopText();
    }
    if (busy == 0 && (pending.empty() || stopping)) break;

    Message m;
    std::string bad;
    if (!poll(MPI_ANY_SOURCE, m, bad)) {
      if (status.due()) {
        report(false);
        updateStopText();  // with --shared-fs no message tells of new checkpoints
      }
      backoff.pause();
      continue;
    }
    backoff.reset();
    Rank& from = ranks[static_cast<size_t>(m.source)];
    if (!bad.empty()) {
      err << "error: rank " << m.source << " sent " << bad << "\n";
      MPI_Abort(MPI_COMM_WORLD, kExitRunFailed);
    }
    if (m.tag == kReady) {
      from.host = m.head.value("host", std::string("?"));
      if (m.head.contains("error") || m.head.value("plan", std::string()) != planDigest(s)) {
        err << "error: " << from.name(m.source) << " "
            << (m.head.contains("error")
                    ? "cannot read the sweep file:\n" + m.head.value("error", std::string())
                    : std::string("reads another sweep from ") + file.string() + "\n")
            << "  every rank reads the sweep file and its graphs at the same path: copy them "
               "to each node as they are here\n";
        MPI_Abort(MPI_COMM_WORLD, kExitBadInput);
      }
      from.ready = true;
      continue;
    }
    if (from.run < 0 || (m.tag != kSync && m.tag != kDone) ||
        m.head.value("run", -1L) != from.run)
      continue;
    Run& run = runs[static_cast<size_t>(from.run)];
    if (!shared_fs && run.write_error.empty()) run.write_error = applyRunFiles(run.dir, m.files);
    if (m.tag == kSync) {
      updateStopText();
      continue;
    }
    from.run = -1;
    --busy;
    updateStopText();
    const std::string log = m.head.value("log", std::string());
    appendLog(run.dir.string() + ".log", log);
    const int code = m.head.value("code", kExitRunFailed);
    if (!run.write_error.empty())
      fail(run, "rank 0", "cannot write the run's files: " + run.write_error);
    else if (code == kExitOk)
      ++done;
    else if (code == kExitInterrupted && stopping)
      continue;  // stopped at a checkpoint; the next sweep resumes it
    else if (code == kExitInterrupted)
      fail(run, from.name(m.source), "interrupted by a signal to that rank");
    else
      fail(run, from.name(m.source), "exit " + std::to_string(code) + ": " + lastErrorLine(log));
  }
  stop_signals.reset();
  const bool stopped = g_stop.load() > 0;
  // Workers that had no run yet still send kReady; it is taken before they are told to stop.
  for (size_t r = 1; !stopped && r < ranks.size(); ++r)
    while (!ranks[r].ready) {
      Message m;
      std::string bad;
      if (!poll(static_cast<int>(r), m, bad)) {
        backoff.pause();
        continue;
      }
      if (m.tag == kReady) ranks[r].ready = true;
    }
  stopWorkers();
  report(true);
  writeFileAtomically(dir / "failures.json", failures.dump(2) + "\n");
  if (stopped) {
    err << "interrupted: " << done << " of " << runs.size()
        << " runs done; every run stopped at a checkpoint. Continue with the same command.\n";
    return kExitInterrupted;
  }
  if (!failures.empty()) {
    err << failures.size() << " of " << runs.size() << " runs failed (listed in "
        << (dir / "failures.json").string() << "); run the same command again to retry them\n";
    return kExitRunFailed;
  }
  out << "done: " << runs.size() << " runs in " << dir.string() << "\n";
  return kExitOk;
}

}  // namespace

int runMpiSweep(const fs::path& file, const NodeRegistry& registry, const SweepOptions& o,
                bool shared_fs, std::ostream& out, std::ostream& err) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = kExitOk;
  if (size < 2) {
    err << "error: --mpi needs at least 2 MPI ranks (rank 0 schedules, the others run): start "
           "it as mpirun -n K skygraph-run sweep FILE --mpi with K >= 2, or leave out --mpi to "
           "run the sweep on this machine\n";
    code = kExitBadInput;
  } else if (rank == 0) {
    code = schedule(size, file, registry, o, shared_fs, out, err);
  } else {
    code = work(file, registry);
  }
  out << std::flush;
  MPI_Finalize();
  return code;
}

}  // namespace skygraph
