// What a run leaves on disk as it goes: the run directory's logs (episodes.csv, events.jsonl)
// and its checkpoints. `skygraph-run` and the app record through this one class, so a run done
// in the app has the same files and `skygraph-run resume` continues it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "engine/core/graph.h"
#include "engine/run/atomic_file.h"
#include "engine/run/run_directory.h"

namespace skygraph {

struct EpisodeResult;

// runs/<graph's stem>-<local time>, under `base`, with -2, -3, ... when that is taken.
std::filesystem::path defaultRunDir(const std::filesystem::path& base, const std::string& stem);

class RunRecorder {
 public:
  explicit RunRecorder(std::unique_ptr<RunDirectory> dir);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // A new run (the directory from RunDirectory::forNewRun): writes graph.json (`frozen`) and
  // run.json (`run`), and opens fresh logs with the header of episodes.csv. Returns an error
  // text, or empty.
  std::string beginNew(const Json& frozen, const Json& run);

  // Opens the logs of a resumed run, each cut back to the bytes its checkpoint counted.
  std::string reopenLogs(std::uintmax_t csv_bytes, std::uintmax_t events_bytes);
  // From here on the graph's events go to events.jsonl and checkpoints hold its modules.
  void attach(Graph& graph, std::uint64_t seed);

  bool hasDir() const { return dir_ != nullptr; }
  RunDirectory& dir() { return *dir_; }
  const std::filesystem::path& path() const { return dir_->path(); }

  // One row of episodes.csv. Returns the error of either log, or empty.
  std::string appendEpisode(const EpisodeResult& r, double wall);
  // One line of events.jsonl (a failed write is kept: see logError).
  void appendEvent(const Json& event);
  // The first write error of either log, or empty.
  std::string logError() const;
  std::string syncEvents() { return events_.sync(); }

  // The state of the run after `done` episodes.
  Json checkpoint(long done, double wall) const;
  // Fsyncs the logs (a checkpoint never counts a byte that is not on disk), writes `ck` into
  // checkpoints/ and keeps the newest `keep` of them. Returns an error text, or empty.
  std::string writeCheckpoint(const Json& ck);
  // The episodes_done of the newest checkpoint written.
  long lastCheckpoint() const { return last_checkpoint_; }
  void setLastCheckpoint(long done) { last_checkpoint_ = done; }
  void setKeepCheckpoints(int keep) { keep_ = keep; }

 private:
  class EventLog;
  std::unique_ptr<RunDirectory> dir_;
  Graph* graph_ = nullptr;
  std::uint64_t seed_ = 1;
  int keep_ = 3;
  long last_checkpoint_ = 0;
  AppendLog csv_;
  AppendLog events_;
  std::unique_ptr<EventLog> event_log_;
};

// Text for a run's files. A string that is not UTF-8 (a path or argument from the command line)
// is written with U+FFFD in its place, where the JSON library would throw and end the run.
std::string runFileText(const Json& j, int indent = -1);
// Shortest text that reads back as `v`.
std::string shortestNumber(double v);
// For run.json: this machine's name, and the time now in UTC (ISO 8601).
std::string runHostName();
std::string isoTimeNow();

}  // namespace skygraph
