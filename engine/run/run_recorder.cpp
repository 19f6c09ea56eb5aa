#include "engine/run/run_recorder.h"

#include <unistd.h>

#include <charconv>
#include <ctime>
#include <iomanip>
#include <sstream>

#include "engine/run/checkpoint.h"
#include "engine/run/episode_loop.h"

namespace skygraph {

namespace fs = std::filesystem;

std::string runFileText(const Json& j, int indent) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

std::string shortestNumber(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string runHostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string isoTimeNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

fs::path defaultRunDir(const fs::path& base, const std::string& stem) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  const fs::path first = base / (stem + "-" + buf);
  fs::path p = first;
  for (int i = 2; fs::exists(p); ++i) p = first.string() + "-" + std::to_string(i);
  return p;
}

namespace {

std::string checkpointName(long episodes) {
  std::ostringstream name;
  name << "episode-" << std::setw(8) << std::setfill('0') << episodes << ".json";
  return name.str();
}

}  // namespace

// A failed write is kept in the log; the run stops (or stops recording) at the end of the
// episode, when it asks logError().
class RunRecorder::EventLog final : public GraphListener {
 public:
  explicit EventLog(AppendLog& out) : out_(out) {}
  void onGraphEvent(const Json& event) override { out_.append(runFileText(event)); }

 private:
  AppendLog& out_;
};

RunRecorder::RunRecorder(std::unique_ptr<RunDirectory> dir) : dir_(std::move(dir)) {}

RunRecorder::~RunRecorder() {
  if (graph_ && event_log_) graph_->removeListener(event_log_.get());
}

std::string RunRecorder::beginNew(const Json& frozen, const Json& run) {
  for (const auto& [name, text] :
       {std::pair<const char*, std::string>{"graph.json", runFileText(frozen, 2)},
        {"run.json", runFileText(run, 2)}})
    if (std::string e = dir_->write(name, text + "\n"); !e.empty()) return e;
  for (auto [name, log] :
       {std::pair<const char*, AppendLog*>{"episodes.csv", &csv_}, {"events.jsonl", &events_}})
    if (std::string e = dir_->openLog(name, std::nullopt, *log); !e.empty()) return e;
  csv_.append("episode,return,steps,actions,sim_time,wall_time");
  return logError();
}

std::string RunRecorder::reopenLogs(std::uintmax_t csv_bytes, std::uintmax_t events_bytes) {
  if (std::string e = dir_->openLog("episodes.csv", csv_bytes, csv_); !e.empty()) return e;
  return dir_->openLog("events.jsonl", events_bytes, events_);
}

void RunRecorder::attach(Graph& graph, std::uint64_t seed) {
  if (graph_ && event_log_) graph_->removeListener(event_log_.get());
  graph_ = &graph;
  seed_ = seed;
  event_log_ = std::make_unique<EventLog>(events_);
  graph.addListener(event_log_.get());
}

std::string RunRecorder::appendEpisode(const EpisodeResult& r, double wall) {
  if (std::string e = logError(); !e.empty()) return e;
  return csv_.append(std::to_string(r.episode) + ',' + shortestNumber(r.total_return) + ',' +
                     std::to_string(r.steps) + ',' + std::to_string(r.actions) + ',' +
                     shortestNumber(r.sim_time) + ',' + shortestNumber(wall));
}

void RunRecorder::appendEvent(const Json& event) { events_.append(runFileText(event)); }

std::string RunRecorder::logError() const {
  return !csv_.error().empty() ? csv_.error() : events_.error();
}

Json RunRecorder::checkpoint(long done, double wall) const {
  Json modules = Json::object();
  for (const auto& m : graph_->modules()) {
    Json state = Json::object();
    m->saveState(state);
    Json rng = Json::array();
    for (auto w : m->rng().state()) rng.push_back(w);
    modules[m->id()] = {{"rng", std::move(rng)}, {"state", std::move(state)}};
  }
  return {{"skygraph_checkpoint", 1},
          {"episodes_done", done},
          {"seed", seed_},
          {"wall_time", wall},
          {"csv_bytes", csv_.bytes()},
          {"events_bytes", events_.bytes()},
          {"structure", graph_->structure()},
          {"modules", std::move(modules)}};
}

std::string RunRecorder::writeCheckpoint(const Json& ck) {
  for (AppendLog* log : {&csv_, &events_})
    if (std::string e = log->sync(); !e.empty()) return e;
  const long episodes = ck.at("episodes_done").get<long>();
  if (std::string e = dir_->write("checkpoints/" + checkpointName(episodes), sealCheckpoint(ck));
      !e.empty())
    return "checkpoint: " + e;
  last_checkpoint_ = episodes;
  // Keep the newest few; older ones only cost disk.
  const std::vector<std::string> all = dir_->checkpoints();
  for (size_t i = 0; i + static_cast<size_t>(keep_) < all.size(); ++i)
    dir_->removeCheckpoint(all[i]);
  return {};
}

}  // namespace skygraph
