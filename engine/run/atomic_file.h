// Writing files so that a crash leaves either the old file or the new one, never a torn one,
// and so that every write is checked: a full disk is an error with the file's name, never a
// silent loss.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace skygraph {

// Writes `data` to path.tmp, fsyncs it, renames it over `path` and fsyncs the folder.
// Returns an error text, or an empty string on success.
std::string writeFileAtomically(const std::filesystem::path& path, std::string_view data);

// The same inside the open folder `dir_fd`, for a plain file `name`: the temp file is created
// exclusively and never through a symlink. `label` names the file in messages.
std::string writeFileAtomicallyAt(int dir_fd, const std::string& name, std::string_view data,
                                  const std::string& label);

// Opens the folder `relative` beneath the open folder `root_fd` one component at a time,
// making missing ones when `create`, and refusing a component that is a symlink (so nothing
// beneath leads elsewhere). Returns the folder's descriptor, or -1 and the reason.
int openFolderBeneath(int root_fd, const std::filesystem::path& relative, bool create,
                      std::string& error);

// writeFileAtomicallyAt for `relative` (subfolders made as needed) beneath the folder `root`.
std::string writeFileBeneath(const std::filesystem::path& root, const std::string& relative,
                             std::string_view data);

// A regular file only, up to `max_bytes` (see readInputFile).
bool readWholeFile(const std::filesystem::path& path, std::string& data,
                   std::uintmax_t max_bytes = std::uintmax_t{1} << 30);

// Every write, fsync and rename of the functions above and of AppendLog goes through these, so
// that tests can make them fail the way a full disk or a broken device would.
struct WriteFaults {
  long long bytes_left = -1;  // writes fail with ENOSPC once this many bytes went; -1: never
  bool fail_fsync = false;    // fsync fails with EIO
  bool fail_rename = false;   // rename fails with EIO
  // Called at each phase of writeFileAtomicallyAt ("before_temp", "mid_write", "before_fsync",
  // "before_rename", "after_rename") with the file's label: where a test kills the process.
  void (*at_phase)(const char* phase, const std::string& label) = nullptr;
};
void setWriteFaults(const WriteFaults& faults);

// Writes all of `data` at the descriptor's position; on failure returns why, and `written`
// says how much reached the file.
std::string writeAll(int fd, std::string_view data, size_t& written);
// 0, or -1 with errno set.
int syncFd(int fd);
int renameAt(int dir_fd, const char* from, const char* to);

// A log opened for appending whole lines (episodes.csv, events.jsonl). It counts only bytes that
// reached the file, and a line that cannot be written whole is cut back off, so the file always
// ends with a whole line and a checkpoint can record where to cut it.
class AppendLog {
 public:
  AppendLog() = default;
  ~AppendLog();
  AppendLog(const AppendLog&) = delete;
  AppendLog& operator=(const AppendLog&) = delete;

  // Takes an open descriptor of a regular file, `size` bytes of it already kept.
  void adopt(int fd, std::uintmax_t size, std::string label);
  // `line` and a newline, whole or not at all. After the first failure every append fails.
  std::string append(std::string_view line);
  // fsync; on failure the log is failed, too.
  std::string sync();
  std::uintmax_t bytes() const { return bytes_; }
  // The first failure, or empty.
  const std::string& error() const { return error_; }
  const std::string& label() const { return label_; }

 private:
  int fd_ = -1;
  std::uintmax_t bytes_ = 0;
  std::string label_;
  std::string error_;
};

}  // namespace skygraph
