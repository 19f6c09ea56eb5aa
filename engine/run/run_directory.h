// A run directory, held open and locked for the whole of a run or resume. Its files are opened
// relative to the folder's descriptor and never through a symlink, created exclusively, and a
// second process on the same folder is refused.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/run/atomic_file.h"

namespace skygraph {

// The names a run directory's own files and folders take; a module's output may take none of
// them (nor their ".tmp" names), so a graph cannot overwrite its own run's records.
bool isRunDirectoryName(std::string_view name);

class RunDirectory {
 public:
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  // For a new run: makes `dir`, or takes an empty folder, or a run directory of ours that never
  // reached its first checkpoint. Refuses a folder that holds anything else, a run that can be
  // resumed, and a folder another skygraph-run holds. Null and the reason on refusal.
  static std::unique_ptr<RunDirectory> forNewRun(const std::filesystem::path& dir,
                                                 std::string& error);
  // For resume: `dir` must hold run.json.
  static std::unique_ptr<RunDirectory> forResume(const std::filesystem::path& dir,
                                                 std::string& error);

  const std::filesystem::path& path() const { return path_; }
  std::string label(const std::string& relative) const { return (path_ / relative).string(); }

  // Atomically (temp file, fsync, rename, fsync of the folder); "checkpoints/NAME" goes to the
  // checkpoints folder. Returns an error text naming the file, or empty.
  std::string write(const std::string& relative, std::string_view data) const;
  std::string read(const std::string& relative, std::uintmax_t max_bytes, std::string& text) const;
  // The names of checkpoints/episode-*.json, oldest first.
  std::vector<std::string> checkpoints() const;
  void removeCheckpoint(const std::string& name) const;
  // The size of a regular file in the folder (a symlink is no file of the run), or nothing.
  std::optional<std::uintmax_t> fileSize(const std::string& name) const;
  // Opens a log for appending: fresh (`keep` empty: an old one is replaced) or kept up to
  // `keep` bytes (what a checkpoint recorded). Returns an error text, or empty.
  std::string openLog(const std::string& name, std::optional<std::uintmax_t> keep,
                      AppendLog& log) const;

 private:
  RunDirectory() = default;
  // Opens path_ and takes run.lock; returns an error text, or empty.
  std::string openAndLock(bool create_lock);
  // Opens (or makes) checkpoints/, refusing a symlink.
  std::string openCheckpoints(bool create);
  int folderFor(const std::string& relative, std::string& name) const;

  std::filesystem::path path_;
  int fd_ = -1;
  int lock_fd_ = -1;
  int checkpoints_fd_ = -1;
};

}  // namespace skygraph
