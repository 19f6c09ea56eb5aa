#include "engine/run/run_directory.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "engine/file/input_file.h"

namespace skygraph {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::string_view, 6> kRunNames = {
    "graph.json", "run.json", "episodes.csv", "events.jsonl", "checkpoints", "run.lock"};

std::string errnoText() {
  return std::strerror(errno);
}

// The entries of the open folder `fd` but "." and "..".
bool listFolder(int fd, std::vector<std::string>& names) {
  const int copy = ::dup(fd);
  if (copy < 0) return false;
  DIR* d = ::fdopendir(copy);
  if (!d) {
    ::close(copy);
    return false;
  }
  ::rewinddir(d);
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") names.push_back(n);
  }
  ::closedir(d);
  return true;
}

bool isEntry(int dir_fd, const char* name) {
  struct stat st {};
  return ::fstatat(dir_fd, name, &st, AT_SYMLINK_NOFOLLOW) == 0;
}

}  // namespace

bool isRunDirectoryName(std::string_view name) {
  for (std::string_view n : kRunNames)
    if (name == n || (name.size() == n.size() + 4 && name.substr(0, n.size()) == n &&
                      name.substr(n.size()) == ".tmp"))
      return true;
  return false;
}

RunDirectory::~RunDirectory() {
  for (int fd : {checkpoints_fd_, fd_, lock_fd_})
    if (fd >= 0) ::close(fd);
}

std::string RunDirectory::openAndLock(bool create_lock) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) return "cannot open the run directory " + path_.string() + ": " + errnoText();
  const int flags = O_RDWR | O_NOFOLLOW | O_CLOEXEC | (create_lock ? O_CREAT : 0);
  lock_fd_ = ::openat(fd_, "run.lock", flags, 0644);
  if (lock_fd_ < 0)
    return "cannot open " + label("run.lock") + ": " + errnoText() +
           (errno == ELOOP ? " (it is a symbolic link)" : "");
  struct stat st {};
  if (::fstat(lock_fd_, &st) != 0 || !S_ISREG(st.st_mode))
    return label("run.lock") + " is not a regular file";
  // The kernel drops the lock when the process ends, however it ends: no stale locks.
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    return errno == EWOULDBLOCK
               ? "another skygraph-run is using " + path_.string() + " (it holds run.lock)"
               : "cannot lock " + label("run.lock") + ": " + errnoText();
  return {};
}

std::string RunDirectory::openCheckpoints(bool create) {
  if (create && ::mkdirat(fd_, "checkpoints", 0755) != 0 && errno != EEXIST)
    return "cannot make " + label("checkpoints") + ": " + errnoText();
  checkpoints_fd_ = ::openat(fd_, "checkpoints", O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (checkpoints_fd_ < 0) {
    if (!create && errno == ENOENT) return {};
    return errno == ELOOP || errno == ENOTDIR
               ? label("checkpoints") +
                     " is a symbolic link or not a folder; a run writes nothing through it"
               : "cannot open " + label("checkpoints") + ": " + errnoText();
  }
  return {};
}

std::unique_ptr<RunDirectory> RunDirectory::forNewRun(const fs::path& dir, std::string& error) {
  std::unique_ptr<RunDirectory> d(new RunDirectory);
  d->path_ = dir;
  std::error_code ec;
  if (dir.has_parent_path()) fs::create_directories(dir.parent_path(), ec);
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    error = "cannot create the run directory " + dir.string() + ": " + errnoText();
    return nullptr;
  }
  {
    const int probe = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (probe < 0) {
      error = "cannot open the run directory " + dir.string() + ": " + errnoText();
      return nullptr;
    }
    std::vector<std::string> names;
    const bool listed = listFolder(probe, names);
    ::close(probe);
    if (!listed) {
      error = "cannot list " + dir.string();
      return nullptr;
    }
    std::sort(names.begin(), names.end());
    for (const auto& n : names)
      if (!isRunDirectoryName(n)) {
        error = dir.string() + " is not empty and is not a run directory (it holds '" + n +
                "'); choose a new or an empty folder for --out";
        return nullptr;
      }
    const bool ours = std::find(names.begin(), names.end(), "run.lock") != names.end();
    const bool has_rows = std::find(names.begin(), names.end(), "episodes.csv") != names.end();
    if (!ours && has_rows) {
      error = dir.string() + " already holds a run; continue it with `skygraph-run resume " +
              dir.string() + "` or choose another --out";
      return nullptr;
    }
  }
  if (error = d->openAndLock(true); !error.empty()) return nullptr;
  if (error = d->openCheckpoints(true); !error.empty()) return nullptr;
  // Under the lock: a run that wrote its first checkpoint can be resumed and is kept; one
  // stopped before that has nothing to lose and starts again here.
  if (!d->checkpoints().empty()) {
    error = dir.string() + " already holds a run; continue it with `skygraph-run resume " +
            dir.string() + "` or choose another --out";
    return nullptr;
  }
  return d;
}

std::unique_ptr<RunDirectory> RunDirectory::forResume(const fs::path& dir, std::string& error) {
  std::unique_ptr<RunDirectory> d(new RunDirectory);
  d->path_ = dir;
  {
    const int probe = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    const bool has_run = probe >= 0 && isEntry(probe, "run.json");
    if (probe >= 0) ::close(probe);
    if (!has_run) {
      error = dir.string() + " is not a run directory (no run.json)";
      return nullptr;
    }
  }
  if (error = d->openAndLock(true); !error.empty()) return nullptr;
  if (error = d->openCheckpoints(false); !error.empty()) return nullptr;
  return d;
}

int RunDirectory::folderFor(const std::string& relative, std::string& name) const {
  const std::string prefix = "checkpoints/";
  if (relative.rfind(prefix, 0) == 0) {
    name = relative.substr(prefix.size());
    return checkpoints_fd_;
  }
  name = relative;
  return fd_;
}

std::string RunDirectory::write(const std::string& relative, std::string_view data) const {
  std::string name;
  const int dir = folderFor(relative, name);
  if (dir < 0) return "cannot write " + label(relative) + ": its folder is not open";
  return writeFileAtomicallyAt(dir, name, data, label(relative));
}

std::string RunDirectory::read(const std::string& relative, std::uintmax_t max_bytes,
                               std::string& text) const {
  std::string name;
  const int dir = folderFor(relative, name);
  if (dir < 0) return "cannot read the file: it does not exist";
  return readInputFileAt(dir, name, max_bytes, text);
}

std::vector<std::string> RunDirectory::checkpoints() const {
  std::vector<std::string> names, out;
  if (checkpoints_fd_ >= 0) listFolder(checkpoints_fd_, names);
  for (const auto& n : names)
    if (n.rfind("episode-", 0) == 0 && n.size() > 5 && n.substr(n.size() - 5) == ".json")
      out.push_back(n);
  std::sort(out.begin(), out.end());
  return out;
}

void RunDirectory::removeCheckpoint(const std::string& name) const {
  if (checkpoints_fd_ >= 0) ::unlinkat(checkpoints_fd_, name.c_str(), 0);
}

std::optional<std::uintmax_t> RunDirectory::fileSize(const std::string& name) const {
  struct stat st {};
  if (::fstatat(fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
    return std::nullopt;
  return static_cast<std::uintmax_t>(st.st_size);
}

std::string RunDirectory::openLog(const std::string& name, std::optional<std::uintmax_t> keep,
                                  AppendLog& log) const {
  int fd = -1;
  if (!keep) {
    // A planted symlink or an old file is removed, never opened; the new file is ours alone.
    if (::unlinkat(fd_, name.c_str(), 0) != 0 && errno != ENOENT)
      return "cannot replace " + label(name) + ": " + errnoText();
    fd = ::openat(fd_, name.c_str(),
                  O_WRONLY | O_APPEND | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) return "cannot create " + label(name) + ": " + errnoText();
  } else {
    fd = ::openat(fd_, name.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
      return "cannot open " + label(name) + ": " +
             (errno == ELOOP ? std::string("it is a symbolic link; a run writes nothing through it")
                             : errnoText());
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      return label(name) + " is not a regular file";
    }
    if (static_cast<std::uintmax_t>(st.st_size) < *keep) {
      ::close(fd);
      return label(name) + " has " + std::to_string(st.st_size) +
             " bytes, fewer than the checkpoint recorded (" + std::to_string(*keep) + ")";
    }
    if (::ftruncate(fd, static_cast<off_t>(*keep)) != 0) {
      const std::string e = errnoText();
      ::close(fd);
      return "cannot cut " + label(name) + " back to the checkpoint: " + e;
    }
  }
  log.adopt(fd, keep.value_or(0), label(name));
  return {};
}

}  // namespace skygraph
