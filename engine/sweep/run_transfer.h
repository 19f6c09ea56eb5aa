// A run directory's files as one message, for sweeps whose workers share no file system with
// rank 0 (sweep_mpi): a worker sends what changed at each checkpoint and at the end, rank 0
// sends a worker the files of a run to resume. The logs (episodes.csv, events.jsonl) travel as
// the bytes added since the last message, the other files whole when they changed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/json_value.h"

namespace skygraph {

struct RunFiles {
  struct File {
    std::string name;         // relative to the run directory
    std::int64_t offset = -1;  // a log's bytes from here on (the file is cut there); -1: whole
    std::string data;
  };
  std::vector<File> files;
  // The checkpoints/episode-*.json the sender holds, when `list_checkpoints`: the receiver
  // removes its others, as the run's keep_checkpoints did on the sender's side.
  std::vector<std::string> checkpoints;
  bool list_checkpoints = false;
};

// `head` (any JSON) and the files as bytes, and back; unpack returns why the bytes are no
// message, or empty.
std::string packMessage(Json head, const RunFiles& files);
std::string unpackMessage(std::string_view bytes, Json& head, RunFiles& files);

// Every file of the run directory, whole (failed-episode checkpoints and lock and temp files
// left out): what a worker needs to resume the run. Returns an error text, or empty.
std::string readRunFiles(const std::filesystem::path& dir, RunFiles& files);

// Writes `files` into `dir` so that the folder is a run directory resume can take whatever
// moment it is cut at: the logs first (fsynced), the other files atomically, the checkpoints
// last, oldest first. Returns an error text naming the file, or empty.
std::string applyRunFiles(const std::filesystem::path& dir, const RunFiles& files);

// What of a run directory changed since the last message.
class RunFileTracker {
 public:
  explicit RunFileTracker(std::filesystem::path dir) : dir_(std::move(dir)) {}
  // The files now in the folder count as sent, but for the logs, which resume cuts back to
  // its checkpoint: they go whole in the first message.
  void markSent();
  std::string changes(RunFiles& files);

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::pair<std::uintmax_t, std::int64_t>> whole_;  // size, mtime
  std::map<std::string, std::uintmax_t> logs_;                            // bytes sent
};

}  // namespace skygraph
