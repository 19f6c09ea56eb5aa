#include "engine/run/runner.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/file/input_file.h"
#include "engine/run/atomic_file.h"
#include "engine/run/checkpoint.h"
#include "engine/run/episode_loop.h"
#include "engine/run/run_directory.h"
#include "engine/run/run_recorder.h"

namespace skygraph {

const char* skygraphVersion() { return "0.1.0"; }

std::string hoursMinutesSeconds(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  std::ostringstream os;
  os << t / 3600 << ":" << std::setw(2) << std::setfill('0') << (t / 60) % 60 << ":"
     << std::setw(2) << std::setfill('0') << t % 60;
  return os.str();
}

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_interrupts{0};
std::atomic<EpisodeLoop*> g_loop{nullptr};

void onSignal(int) {
  if (g_interrupts.fetch_add(1) >= 1) {
    if (EpisodeLoop* l = g_loop.load()) l->requestStop();
  }
}

// Builds the graph a checkpoint recorded, structure changes made during the run included.
std::unique_ptr<Graph> graphFromStructure(const Json& s, const NodeRegistry& registry,
                                          std::uint64_t seed, std::string& error) {
  auto g = std::make_unique<Graph>(registry, seed);
  for (const Json& n : s.at("nodes")) {
    AddModule add{n.at("id"), n.at("type"), n.at("params")};
    auto m = registry.create(add.type);
    if (!m) {
      error = "the checkpoint names node type '" + add.type + "', which this build lacks";
      return nullptr;
    }
    for (const auto& [name, value] : add.params.items()) {
      ParamBase* p = m->param(name);
      if (!p || p->set(value)) {
        error = "node '" + add.id + "': parameter '" + name + "' no longer fits its type";
        return nullptr;
      }
    }
    if (n.contains("input_dir")) m->setInputDirectory(n.at("input_dir").get<std::string>());
    if (auto problems = m->configure(); !problems.empty()) {
      error = "node '" + add.id + "': " + problems.front().message;
      return nullptr;
    }
    g->add(std::move(m), add.id);
  }
  for (const Json& l : s.at("links")) {
    if (auto e = g->connect(l.at("from").get<std::string>(), l.at("to").get<std::string>())) {
      error = *e;
      return nullptr;
    }
  }
  return g;
}

struct Session {
  const NodeRegistry& registry;
  std::unique_ptr<Graph> graph;
  std::unique_ptr<RunRecorder> rec;  // after `graph`: it leaves the graph's listeners first
  EpisodeLoop* loop = nullptr;
  std::uint64_t seed = 1;
  long target = 0;
  long done = 0;
  long checkpoint_every = 0;
  double wall_offset = 0;  // wall seconds of earlier sessions of this run
  bool progress = false;
  std::function<void(long)> on_checkpoint;

  explicit Session(const NodeRegistry& r) : registry(r) {}

  bool findLoop(std::ostream& err) {
    for (const auto& m : graph->modules())
      if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
    if (!loop) err << "error: the graph has no EpisodeLoop node\n";
    return loop != nullptr;
  }

  Json checkpoint(double wall) const { return rec->checkpoint(done, wall); }

  bool writeCheckpoint(const Json& ck, std::ostream& err) {
    if (const std::string e = rec->writeCheckpoint(ck); !e.empty()) {
      err << "error: " << escapeControl(e) << "\n";
      return false;
    }
    return true;
  }

  // A write failed: the files hold whole rows only. `at_start` (the state before the episode
  // whose records failed, when one was kept) becomes the checkpoint, so that a resume once there
  // is room again repeats that episode; without it, resume goes back to the last checkpoint.
  int stopOnWriteError(const std::string& what, const Json* at_start, std::ostream& out,
                       std::ostream& err) {
    if (progress) out << "\n";
    err << "error: " << escapeControl(what) << "\n  the run stopped after episode " << done
        << " of " << target << "; every row written is intact.";
    std::ostringstream ck_err;
    if (at_start && writeCheckpoint(*at_start, ck_err))
      err << " Once there is room, continue with: skygraph-run resume " << rec->path().string()
          << "\n";
    else
      err << " No checkpoint was written for it"
          << (ck_err.str().empty() ? std::string()
                                   : " (" + ck_err.str().substr(0, ck_err.str().size() - 1) + ")")
          << "; once there is room, skygraph-run resume " << rec->path().string()
          << " continues from the checkpoint of episode " << rec->lastCheckpoint() << "\n";
    return kExitRunFailed;
  }

  int execute(std::ostream& out, std::ostream& err) {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto last_print = t0;
    const long first = done;
    double last_return = 0;
    g_loop.store(loop);
    struct LoopGuard {
      ~LoopGuard() { g_loop.store(nullptr); }
    } guard;
    auto wall = [&] { return wall_offset + std::chrono::duration<double>(clock::now() - t0).count(); };
    Json at_start;
    bool kept = false;  // at_start holds the state before the episode in progress
    bool cut = false;
    double snapshot_cost = 0, last_episode = 0;
    try {
      while (done < target) {
        if (g_interrupts.load() > 0) break;
        // What a checkpoint holds if this episode is cut short or its records cannot be written.
        // Kept only where it costs under 5% of an episode: a second Ctrl-C can only cut an
        // episode long enough to press it in; a short one is repeated from the last checkpoint.
        const auto e0 = clock::now();
        kept = done == first || last_episode >= 20 * snapshot_cost;
        if (kept) {
          at_start = checkpoint(wall());
          snapshot_cost = std::chrono::duration<double>(clock::now() - e0).count();
        }
        const auto r0 = clock::now();
        const EpisodeResult r = loop->runEpisode(done);
        last_episode = std::chrono::duration<double>(clock::now() - r0).count();
        if (r.end_reason == "stopped") {  // cut short by a second interrupt: not recorded
          cut = true;
          break;
        }
        if (!std::isfinite(r.total_return))
          throw RunFailure(loop->id(), "the return is " + shortestNumber(r.total_return) +
                                           ": a module sent a reward that is not a finite number");
        if (const std::string e = rec->appendEpisode(r, wall()); !e.empty())
          return stopOnWriteError(e, kept ? &at_start : nullptr, out, err);
        ++done;
        last_return = r.total_return;
        if (checkpoint_every > 0 && done % checkpoint_every == 0 && done < target) {
          if (!writeCheckpoint(checkpoint(wall()), err)) return kExitRunFailed;
          if (on_checkpoint) on_checkpoint(done);
        }
        if (progress) {
          const auto now = clock::now();
          if (now - last_print > std::chrono::milliseconds(200) || done == target) {
            last_print = now;
            const double elapsed = std::chrono::duration<double>(now - t0).count();
            const double rate = (done - first) / std::max(elapsed, 1e-9);
            out << "\r  episode " << done << "/" << target << "  return " << std::setprecision(4)
                << last_return << "  " << std::fixed << std::setprecision(rate < 100 ? 1 : 0)
                << rate << std::defaultfloat << " episodes/s  ETA "
                << hoursMinutesSeconds((target - done) / rate) << "   " << std::flush;
          }
        }
      }
    } catch (const RunFailure& f) {
      if (progress) out << "\n";
      const std::string failed = "checkpoints/failed-episode-" + std::to_string(done) + ".json";
      const std::string fe = rec->dir().write(failed, sealCheckpoint(checkpoint(wall())));
      err << "error: episode " << done << ": module '" << f.moduleId()
          << "': " << escapeControl(f.what());
      if (fe.empty())
        err << "\n  the state at the failure is in " << rec->dir().label(failed)
            << "; the last good checkpoint is kept for resume\n";
      else
        err << "\n  the state at the failure could not be saved (" << fe
            << "); the last good checkpoint is kept for resume\n";
      Json ev = {{"type", "failure"}, {"module", f.moduleId()}, {"message", f.what()},
                 {"episode", done}};
      rec->appendEvent(ev);
      rec->syncEvents();
      return kExitRunFailed;
    }
    if (progress) out << "\n";
    // After a cut, only the state from before the episode may be saved: the cut episode is
    // neither learned from nor counted.
    const Json final_state = cut ? Json() : checkpoint(wall());
    const Json* to_save = cut ? (kept ? &at_start : nullptr) : &final_state;
    if (const std::string e = rec->logError(); !e.empty()) return stopOnWriteError(e, to_save, out, err);
    if (to_save && !writeCheckpoint(*to_save, err)) return kExitRunFailed;
    const double elapsed = std::chrono::duration<double>(clock::now() - t0).count();
    if (done < target) {
      err << "interrupted after episode " << done << " of " << target;
      if (!cut)
        err << "; checkpoint written.";
      else if (to_save)
        err << " (the episode in progress was cut short and will run again); checkpoint written.";
      else
        err << " (the episode in progress was cut short); resume continues from the checkpoint of "
               "episode "
            << rec->lastCheckpoint() << ".";
      err << " Continue with: skygraph-run resume " << rec->path().string() << "\n";
      return kExitInterrupted;
    }
    out << "done: " << done - first << " episodes in " << std::setprecision(3) << elapsed << " s ("
        << std::fixed << std::setprecision(0) << (done - first) / std::max(elapsed, 1e-9)
        << std::defaultfloat << " episodes/s), last return " << std::setprecision(4) << last_return
        << ", run directory " << rec->path().string() << "\n";
    return kExitOk;
  }
};

}  // namespace

void installInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // Past `ulimit -f` a write then fails with EFBIG, which the run reports, instead of the
  // process dying with rows half written.
  signal(SIGXFSZ, SIG_IGN);
}

void requestInterrupt() { onSignal(SIGINT); }
void clearInterrupt() { g_interrupts.store(0); }

int startRun(const RunOptions& o, const NodeRegistry& registry, std::ostream& out,
             std::ostream& err) {
  LoadOptions lo;
  lo.sets = o.sets;
  lo.max_modules = o.max_modules;
  LoadResult loaded = loadGraphFile(o.graph_file, registry, lo);
  if (!loaded.ok()) {
    err << formatProblems(loaded.problems);
    return kExitBadInput;
  }

  Session s(registry);
  s.graph = std::move(loaded.graph);
  s.seed = o.seed.value_or(loaded.default_seed);
  s.graph->reseed(s.seed);
  s.target = o.episodes.value_or(loaded.default_episodes);
  s.checkpoint_every = o.checkpoint_every;
  if (o.keep_checkpoints < 1) {
    err << "error: keep_checkpoints must be at least 1 (0 would delete every checkpoint)\n";
    return kExitBadInput;
  }
  s.progress = o.progress;
  s.on_checkpoint = o.on_checkpoint;
  if (!s.findLoop(err)) return kExitBadInput;

  Json sets = Json::object();
  for (const auto& [k, v] : o.sets) sets[k] = v;
  const Json run = {{"skygraph_version", skygraphVersion()},
                    {"graph", o.graph_file.string()},
                    {"name", loaded.name},
                    {"seed", s.seed},
                    {"episodes", s.target},
                    {"checkpoint_every", s.checkpoint_every},
                    {"keep_checkpoints", o.keep_checkpoints},
                    {"sets", sets},
                    {"arguments", o.arguments},
                    {"host", runHostName()},
                    {"started", isoTimeNow()}};
  std::string error;
  auto dir = RunDirectory::forNewRun(
      o.out_dir.empty() ? defaultRunDir("runs", o.graph_file.stem().string()) : o.out_dir, error);
  if (!dir) {
    err << "error: " << escapeControl(error) << "\n";
    return kExitBadInput;
  }
  s.rec = std::make_unique<RunRecorder>(std::move(dir));
  if (const std::string e = s.rec->beginNew(loaded.frozen, run); !e.empty()) {
    err << "error: " << escapeControl(e) << "\n";
    return kExitRunFailed;
  }
  s.rec->setKeepCheckpoints(o.keep_checkpoints);
  s.rec->attach(*s.graph, s.seed);
  s.graph->setRunDirectory(s.rec->path());
  try {
    s.graph->resetAll();
  } catch (const RunFailure& f) {
    // A module that refuses its inputs (a BF file of another dimension, say) stops the run
    // before the first episode, as a bad input.
    err << "error: module '" << f.moduleId() << "': " << escapeControl(f.what()) << "\n";
    return kExitBadInput;
  }
  s.rec->appendEvent(Json({{"type", "run_start"}, {"seed", s.seed}, {"episodes", s.target}}));
  if (const std::string e = s.rec->logError(); !e.empty()) {
    err << "error: " << escapeControl(e) << "\n";
    return kExitRunFailed;
  }
  // From the first checkpoint on, whatever stops the run, resume can continue it.
  if (!s.writeCheckpoint(s.checkpoint(0), err)) return kExitRunFailed;
  return s.execute(out, err);
}

namespace {

std::string joinArguments(const Json& run) {
  std::string line = "skygraph-run";
  if (!run.contains("arguments") || !run.at("arguments").is_array())
    return line + " run GRAPH --out DIR";
  for (const Json& a : run.at("arguments")) {
    if (!a.is_string()) return "skygraph-run run GRAPH --out DIR";
    const std::string s = a.get<std::string>();
    const bool plain =
        !s.empty() &&
        s.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=,:+@") ==
            std::string::npos;
    std::string q;
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += " " + (plain ? s : "'" + q + "'");
  }
  return escapeControl(line);
}

}  // namespace

int resumeRun(const fs::path& path, std::optional<long> episodes, bool progress,
              const NodeRegistry& registry, std::ostream& out, std::ostream& err,
              const std::function<void(long)>& on_checkpoint) {
  Session s(registry);
  std::string error;
  s.rec = std::make_unique<RunRecorder>(RunDirectory::forResume(path, error));
  if (!s.rec->hasDir()) {
    err << "error: " << escapeControl(error) << "\n";
    return kExitBadInput;
  }
  const std::string run_label = s.rec->dir().label("run.json");
  std::string text;
  if (const std::string e = s.rec->dir().read("run.json", kMaxInputFileBytes, text); !e.empty()) {
    err << "error: " << run_label << ": " << e << "\n";
    return kExitBadInput;
  }
  const Json run = Json::parse(text, nullptr, false);
  if (run.is_discarded() || !run.is_object()) {
    err << "error: " << run_label << " is not valid JSON\n";
    return kExitBadInput;
  }
  // run.json is a file a user may edit: each field is checked, never trusted.
  constexpr auto kMaxLong = static_cast<std::uint64_t>(std::numeric_limits<long>::max());
  auto count = [&](const char* name, std::uint64_t min, std::uint64_t max, std::uint64_t fallback,
                   bool required, std::uint64_t& v) {
    if (!run.contains(name)) {
      if (required) err << "error: " << run_label << ": \"" << name << "\" is missing\n";
      v = fallback;
      return !required;
    }
    const Json& j = run.at(name);
    if (!j.is_number_unsigned() || j.get<std::uint64_t>() < min || j.get<std::uint64_t>() > max) {
      err << "error: " << run_label << ": \"" << name << "\" must be a whole number >= " << min
          << (max < kMaxLong ? " and <= " + std::to_string(max) : std::string())
          << (std::string(name) == "keep_checkpoints" ? " (0 would delete every checkpoint)" : "")
          << ", not " << escapeControl(runFileText(j)) << "\n";
      return false;
    }
    v = j.get<std::uint64_t>();
    return true;
  };
  std::uint64_t run_episodes = 0, every = 0, keep = 3;
  if (!count("episodes", 1, kMaxLong, 0, true, run_episodes) ||
      !count("checkpoint_every", 0, kMaxLong, 0, false, every) ||
      !count("keep_checkpoints", 1, 1000000, 3, false, keep))
    return kExitBadInput;

  // The newest checkpoint that reads back whole, with the right checksum and counts of bytes
  // that are on disk; the ones skipped are reported, on the terminal and in events.jsonl.
  const auto csv_size = s.rec->dir().fileSize("episodes.csv");
  const auto events_size = s.rec->dir().fileSize("events.jsonl");
  for (const auto& [name, size] :
       {std::pair{"episodes.csv", csv_size}, {"events.jsonl", events_size}})
    if (!size) {
      err << "error: " << s.rec->dir().label(name)
          << " is missing, or is a symbolic link or not a regular file; resume writes nothing "
             "through it\n";
      return kExitBadInput;
    }
  const std::vector<std::string> all = s.rec->dir().checkpoints();
  std::vector<std::string> skipped;
  Json ck;
  std::string ck_path;
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    const std::string label = s.rec->dir().label("checkpoints/" + *it);
    std::string t, why;
    if (std::string e = s.rec->dir().read("checkpoints/" + *it, std::uintmax_t{1} << 30, t); !e.empty())
      why = e;
    else
      why = openCheckpoint(t, ck);
    if (why.empty()) {
      const auto csv_bytes = ck.at("csv_bytes").get<std::uintmax_t>();
      const auto events_bytes = ck.at("events_bytes").get<std::uintmax_t>();
      if (csv_bytes > *csv_size)
        why = "it counts " + std::to_string(csv_bytes) + " bytes of episodes.csv, which has " +
              std::to_string(*csv_size);
      else if (events_bytes > *events_size)
        why = "it counts " + std::to_string(events_bytes) + " bytes of events.jsonl, which has " +
              std::to_string(*events_size);
    }
    if (why.empty()) {
      ck_path = label;
      break;
    }
    err << "warning: skipping unreadable checkpoint " << label << ": " << why << "\n";
    skipped.push_back(label + ": " + why);
  }
  if (ck_path.empty()) {
    if (all.empty())
      err << "error: " << path.string()
          << " has no checkpoint to resume from: the run stopped before its first episode. "
             "Start it again (the same --out is taken) with:\n  "
          << joinArguments(run) << "\n";
    else
      err << "error: " << path.string() << " has no good checkpoint to resume from (" << all.size()
          << (all.size() == 1 ? " checkpoint, damaged" : " checkpoints, all damaged") << ")\n";
    return kExitBadInput;
  }

  s.seed = ck.at("seed").get<std::uint64_t>();
  s.done = ck.at("episodes_done").get<long>();
  s.rec->setLastCheckpoint(s.done);
  s.wall_offset = ck.at("wall_time").get<double>();
  s.target = episodes.value_or(static_cast<long>(run_episodes));
  s.checkpoint_every = static_cast<long>(every);
  s.rec->setKeepCheckpoints(static_cast<int>(keep));
  s.progress = progress;
  s.on_checkpoint = on_checkpoint;
  try {
    s.graph = graphFromStructure(ck.at("structure"), registry, s.seed, error);
  } catch (const Json::exception& e) {
    error = e.what();
  }
  if (!s.graph) {
    err << "error: " << ck_path << ": " << escapeControl(error) << "\n";
    return kExitBadInput;
  }
  if (!s.findLoop(err)) return kExitBadInput;
  s.graph->setRunDirectory(path);
  try {
    s.graph->resetAll();
    for (const auto& m : s.graph->modules()) {
      const Json& saved = ck.at("modules").at(m->id());
      Rng::State st{};
      for (size_t i = 0; i < st.size(); ++i) st[i] = saved.at("rng").at(i).get<std::uint64_t>();
      m->rng().setState(st);
      m->loadState(saved.at("state"));
    }
  } catch (const std::exception& e) {
    err << "error: " << ck_path << ": module state does not load: " << escapeControl(e.what())
        << "\n";
    return kExitBadInput;
  }
  // Drop what was written after the checkpoint: those episodes run again.
  if (const std::string e = s.rec->reopenLogs(ck.at("csv_bytes").get<std::uintmax_t>(),
                                              ck.at("events_bytes").get<std::uintmax_t>());
      !e.empty()) {
    err << "error: " << escapeControl(e) << "\n";
    return kExitBadInput;
  }
  s.rec->attach(*s.graph, s.seed);
  for (const auto& w : skipped)
    s.rec->appendEvent(Json({{"type", "warning"}, {"message", "skipped checkpoint " + w}}));
  s.rec->appendEvent(Json({{"type", "resume"}, {"from_episode", s.done}, {"episodes", s.target}}));
  if (const std::string e = s.rec->logError(); !e.empty()) {
    err << "error: " << escapeControl(e) << "\n";
    return kExitRunFailed;
  }
  if (s.done >= s.target) {
    out << "nothing to do: the run has " << s.done << " of " << s.target << " episodes\n";
    return kExitOk;
  }
  return s.execute(out, err);
}

}  // namespace skygraph
