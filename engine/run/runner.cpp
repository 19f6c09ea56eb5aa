#include "engine/run/runner.h"

#include <unistd.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"
#include "engine/file/graph_file.h"
#include "engine/run/atomic_file.h"
#include "engine/run/episode_loop.h"

namespace skygraph {

const char* skygraphVersion() { return "0.1.0"; }

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_interrupts{0};
std::atomic<EpisodeLoop*> g_loop{nullptr};

void onSignal(int) {
  if (g_interrupts.fetch_add(1) >= 1) {
    if (EpisodeLoop* l = g_loop.load()) l->requestStop();
  }
}

std::string number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string isoTime() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string hostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  std::ostringstream os;
  os << t / 3600 << ":" << std::setw(2) << std::setfill('0') << (t / 60) % 60 << ":"
     << std::setw(2) << std::setfill('0') << t % 60;
  return os.str();
}

fs::path checkpointPath(const fs::path& dir, long episodes) {
  std::ostringstream name;
  name << "episode-" << std::setw(8) << std::setfill('0') << episodes << ".json";
  return dir / "checkpoints" / name.str();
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

// An append-only log that counts what it wrote, so a checkpoint can record where to cut it.
struct LogFile {
  std::ofstream stream;
  std::uintmax_t bytes = 0;

  bool open(const fs::path& path, std::uintmax_t size) {
    stream.open(path, std::ios::binary | std::ios::app);
    bytes = size;
    return static_cast<bool>(stream);
  }
  void write(const std::string& line) {
    stream << line << '\n';
    bytes += line.size() + 1;
  }
};

class EventLog final : public GraphListener {
 public:
  explicit EventLog(LogFile& out) : out_(out) {}
  void onGraphEvent(const Json& event) override { out_.write(event.dump()); }

 private:
  LogFile& out_;
};

struct Session {
  const NodeRegistry& registry;
  fs::path dir;
  std::unique_ptr<Graph> graph;
  EpisodeLoop* loop = nullptr;
  std::uint64_t seed = 1;
  long target = 0;
  long done = 0;
  long checkpoint_every = 0;
  int keep_checkpoints = 3;
  double wall_offset = 0;  // wall seconds of earlier sessions of this run
  bool progress = false;
  LogFile csv;
  LogFile events;
  std::unique_ptr<EventLog> event_log;

  explicit Session(const NodeRegistry& r) : registry(r) {}

  bool findLoop(std::ostream& err) {
    for (const auto& m : graph->modules())
      if (auto* l = dynamic_cast<EpisodeLoop*>(m.get())) loop = l;
    if (!loop) err << "error: the graph has no EpisodeLoop node\n";
    return loop != nullptr;
  }

  void attachEventLog() {
    event_log = std::make_unique<EventLog>(events);
    graph->addListener(event_log.get());
  }

  Json checkpoint(double wall) {
    csv.stream.flush();
    events.stream.flush();
    Json modules = Json::object();
    for (const auto& m : graph->modules()) {
      Json state = Json::object();
      m->saveState(state);
      Json rng = Json::array();
      for (auto w : m->rng().state()) rng.push_back(w);
      modules[m->id()] = {{"rng", std::move(rng)}, {"state", std::move(state)}};
    }
    return {{"skygraph_checkpoint", 1},
            {"episodes_done", done},
            {"seed", seed},
            {"wall_time", wall},
            {"csv_bytes", csv.bytes},
            {"events_bytes", events.bytes},
            {"structure", graph->structure()},
            {"modules", std::move(modules)}};
  }

  bool writeCheckpoint(double wall, std::ostream& err) {
    const fs::path path = checkpointPath(dir, done);
    const std::string e = writeFileAtomically(path, checkpoint(wall).dump());
    if (!e.empty()) {
      err << "error: checkpoint: " << e << "\n";
      return false;
    }
    // Keep the newest few; older ones only cost disk.
    std::vector<fs::path> all;
    for (const auto& entry : fs::directory_iterator(dir / "checkpoints"))
      if (entry.path().extension() == ".json" &&
          entry.path().filename().string().rfind("episode-", 0) == 0)
        all.push_back(entry.path());
    std::sort(all.begin(), all.end());
    for (size_t i = 0; i + static_cast<size_t>(keep_checkpoints) < all.size(); ++i)
      fs::remove(all[i]);
    return true;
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
    try {
      while (done < target) {
        if (g_interrupts.load() > 0) break;
        const EpisodeResult r = loop->runEpisode(done);
        if (r.end_reason == "stopped") break;  // cut short by a second interrupt: not recorded
        if (!std::isfinite(r.total_return))
          throw RunFailure(loop->id(), "the return is " + number(r.total_return) +
                                           ": a module sent a reward that is not a finite number");
        csv.write(std::to_string(r.episode) + ',' + number(r.total_return) + ',' +
                  std::to_string(r.steps) + ',' + std::to_string(r.actions) + ',' +
                  number(r.sim_time) + ',' + number(wall()));
        csv.stream.flush();
        ++done;
        last_return = r.total_return;
        if (checkpoint_every > 0 && done % checkpoint_every == 0 && done < target)
          if (!writeCheckpoint(wall(), err)) return kExitRunFailed;
        if (progress) {
          const auto now = clock::now();
          if (now - last_print > std::chrono::milliseconds(200) || done == target) {
            last_print = now;
            const double elapsed = std::chrono::duration<double>(now - t0).count();
            const double rate = (done - first) / std::max(elapsed, 1e-9);
            out << "\r  episode " << done << "/" << target << "  return " << std::setprecision(4)
                << last_return << "  " << std::fixed << std::setprecision(rate < 100 ? 1 : 0)
                << rate << std::defaultfloat << " episodes/s  ETA "
                << duration((target - done) / rate) << "   " << std::flush;
          }
        }
      }
    } catch (const RunFailure& f) {
      if (progress) out << "\n";
      const fs::path failed = dir / "checkpoints" / ("failed-episode-" + std::to_string(done) + ".json");
      writeFileAtomically(failed, checkpoint(wall()).dump());
      err << "error: episode " << done << ": module '" << f.moduleId() << "': " << f.what()
          << "\n  the state at the failure is in " << failed.string()
          << "; the last good checkpoint is kept for resume\n";
      Json ev = {{"type", "failure"}, {"module", f.moduleId()}, {"message", f.what()},
                 {"episode", done}};
      events.write(ev.dump());
      events.stream.flush();
      return kExitRunFailed;
    }
    if (progress) out << "\n";
    if (!writeCheckpoint(wall(), err)) return kExitRunFailed;
    const double elapsed = std::chrono::duration<double>(clock::now() - t0).count();
    if (done < target) {
      err << "interrupted after episode " << done << " of " << target
          << "; checkpoint written. Continue with: skygraph-run resume " << dir.string() << "\n";
      return kExitInterrupted;
    }
    out << "done: " << done - first << " episodes in " << std::setprecision(3) << elapsed << " s ("
        << std::fixed << std::setprecision(0) << (done - first) / std::max(elapsed, 1e-9)
        << std::defaultfloat << " episodes/s), last return " << std::setprecision(4) << last_return << ", run directory "
        << dir.string() << "\n";
    return kExitOk;
  }
};

fs::path defaultRunDir(const fs::path& graph_file) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  fs::path base = fs::path("runs") / (graph_file.stem().string() + "-" + buf);
  fs::path p = base;
  for (int i = 2; fs::exists(p); ++i) p = base.string() + "-" + std::to_string(i);
  return p;
}

}  // namespace

void installInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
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
  s.keep_checkpoints = std::max(1, o.keep_checkpoints);
  s.progress = o.progress;
  s.dir = o.out_dir.empty() ? defaultRunDir(o.graph_file) : o.out_dir;
  if (!s.findLoop(err)) return kExitBadInput;

  std::error_code ec;
  if (fs::exists(s.dir / "episodes.csv", ec)) {
    err << "error: " << s.dir.string()
        << " already holds a run; continue it with `skygraph-run resume " << s.dir.string()
        << "` or choose another --out\n";
    return kExitBadInput;
  }
  fs::create_directories(s.dir / "checkpoints", ec);
  if (ec) {
    err << "error: cannot create the run directory " << s.dir.string() << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  Json sets = Json::object();
  for (const auto& [k, v] : o.sets) sets[k] = v;
  const Json run = {{"skygraph_version", skygraphVersion()},
                    {"graph", o.graph_file.string()},
                    {"name", loaded.name},
                    {"seed", s.seed},
                    {"episodes", s.target},
                    {"checkpoint_every", s.checkpoint_every},
                    {"keep_checkpoints", s.keep_checkpoints},
                    {"sets", sets},
                    {"arguments", o.arguments},
                    {"host", hostName()},
                    {"started", isoTime()}};
  for (const auto& [name, text] : {std::pair<const char*, std::string>{"graph.json", loaded.frozen.dump(2)},
                                   {"run.json", run.dump(2)}}) {
    const std::string e = writeFileAtomically(s.dir / name, text + "\n");
    if (!e.empty()) {
      err << "error: " << e << "\n";
      return kExitBadInput;
    }
  }
  if (!s.csv.open(s.dir / "episodes.csv", 0) || !s.events.open(s.dir / "events.jsonl", 0)) {
    err << "error: cannot write in the run directory " << s.dir.string() << "\n";
    return kExitBadInput;
  }
  s.csv.write("episode,return,steps,actions,sim_time,wall_time");
  s.attachEventLog();
  s.graph->setRunDirectory(s.dir);
  try {
    s.graph->resetAll();
  } catch (const RunFailure& f) {
    // A module that refuses its inputs (a BF file of another dimension, say) stops the run
    // before the first episode, as a bad input.
    err << "error: module '" << f.moduleId() << "': " << f.what() << "\n";
    return kExitBadInput;
  }
  s.events.write(Json({{"type", "run_start"}, {"seed", s.seed}, {"episodes", s.target}}).dump());
  return s.execute(out, err);
}

int resumeRun(const fs::path& dir, std::optional<long> episodes, bool progress,
              const NodeRegistry& registry, std::ostream& out, std::ostream& err) {
  std::string text;
  if (!readWholeFile(dir / "run.json", text)) {
    err << "error: " << dir.string() << " is not a run directory (no run.json)\n";
    return kExitBadInput;
  }
  const Json run = Json::parse(text, nullptr, false);
  if (run.is_discarded() || !run.is_object()) {
    err << "error: " << (dir / "run.json").string() << " is not valid JSON\n";
    return kExitBadInput;
  }
  // The newest checkpoint that reads back whole; a torn one cannot exist, a hand-edited one can.
  std::vector<fs::path> all;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir / "checkpoints", ec))
    if (entry.path().filename().string().rfind("episode-", 0) == 0 &&
        entry.path().extension() == ".json")
      all.push_back(entry.path());
  std::sort(all.rbegin(), all.rend());
  Json ck;
  fs::path ck_path;
  for (const auto& p : all) {
    std::string t;
    if (!readWholeFile(p, t)) continue;
    ck = Json::parse(t, nullptr, false);
    if (!ck.is_discarded() && ck.is_object() && ck.contains("structure")) {
      ck_path = p;
      break;
    }
    err << "warning: skipping unreadable checkpoint " << p.string() << "\n";
  }
  if (ck_path.empty()) {
    err << "error: " << dir.string() << " has no checkpoint to resume from\n";
    return kExitBadInput;
  }

  Session s(registry);
  s.dir = dir;
  try {
    s.seed = ck.at("seed").get<std::uint64_t>();
    s.done = ck.at("episodes_done").get<long>();
    s.wall_offset = ck.at("wall_time").get<double>();
    s.target = episodes.value_or(run.at("episodes").get<long>());
    s.checkpoint_every = run.value("checkpoint_every", 0L);
    s.keep_checkpoints = run.value("keep_checkpoints", 3);
  } catch (const Json::exception& e) {
    err << "error: " << ck_path.string() << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  s.progress = progress;
  std::string error;
  try {
    s.graph = graphFromStructure(ck.at("structure"), registry, s.seed, error);
  } catch (const Json::exception& e) {
    error = e.what();
  }
  if (!s.graph) {
    err << "error: " << ck_path.string() << ": " << error << "\n";
    return kExitBadInput;
  }
  if (!s.findLoop(err)) return kExitBadInput;
  s.graph->setRunDirectory(dir);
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
    err << "error: " << ck_path.string() << ": module state does not load: " << e.what() << "\n";
    return kExitBadInput;
  }
  // Drop what was written after the checkpoint: those episodes run again.
  const auto csv_bytes = ck.at("csv_bytes").get<std::uintmax_t>();
  const auto events_bytes = ck.at("events_bytes").get<std::uintmax_t>();
  fs::resize_file(dir / "episodes.csv", csv_bytes, ec);
  if (!ec) fs::resize_file(dir / "events.jsonl", events_bytes, ec);
  if (ec || !s.csv.open(dir / "episodes.csv", csv_bytes) ||
      !s.events.open(dir / "events.jsonl", events_bytes)) {
    err << "error: cannot rewrite the logs of " << dir.string() << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  s.attachEventLog();
  s.events.write(
      Json({{"type", "resume"}, {"from_episode", s.done}, {"episodes", s.target}}).dump());
  if (s.done >= s.target) {
    out << "nothing to do: the run has " << s.done << " of " << s.target << " episodes\n";
    return kExitOk;
  }
  return s.execute(out, err);
}

}  // namespace skygraph
