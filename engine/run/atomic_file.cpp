#include "engine/run/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>

#include "engine/file/input_file.h"

namespace skygraph {

namespace {

std::mutex g_faults_mutex;
WriteFaults g_faults;
std::atomic<bool> g_faults_on{false};

std::string errnoText(int e) {
  return std::strerror(e);
}

struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
};

}  // namespace

void setWriteFaults(const WriteFaults& faults) {
  std::lock_guard lock(g_faults_mutex);
  g_faults = faults;
  g_faults_on.store(faults.bytes_left >= 0 || faults.fail_fsync || faults.fail_rename ||
                    faults.at_phase != nullptr);
}

namespace {

void phase(const char* name, const std::string& label) {
  if (!g_faults_on.load()) return;
  void (*hook)(const char*, const std::string&) = nullptr;
  {
    std::lock_guard lock(g_faults_mutex);
    hook = g_faults.at_phase;
  }
  if (hook) hook(name, label);
}

}  // namespace

std::string writeAll(int fd, std::string_view data, size_t& written) {
  written = 0;
  while (written < data.size()) {
    size_t want = data.size() - written;
    if (g_faults_on.load()) {
      std::lock_guard lock(g_faults_mutex);
      if (g_faults.bytes_left >= 0) {
        if (g_faults.bytes_left == 0) return errnoText(ENOSPC);
        want = std::min<size_t>(want, static_cast<size_t>(g_faults.bytes_left));
        g_faults.bytes_left -= static_cast<long long>(want);
      }
    }
    const ssize_t n = ::write(fd, data.data() + written, want);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errnoText(errno);
    }
    if (n == 0) return errnoText(ENOSPC);
    written += static_cast<size_t>(n);
  }
  return {};
}

int syncFd(int fd) {
  if (g_faults_on.load()) {
    std::lock_guard lock(g_faults_mutex);
    if (g_faults.fail_fsync) {
      errno = EIO;
      return -1;
    }
  }
  return ::fsync(fd);
}

int renameAt(int dir_fd, const char* from, const char* to) {
  if (g_faults_on.load()) {
    std::lock_guard lock(g_faults_mutex);
    if (g_faults.fail_rename) {
      errno = EIO;
      return -1;
    }
  }
  return ::renameat(dir_fd, from, dir_fd, to);
}

std::string writeFileAtomicallyAt(int dir_fd, const std::string& name, std::string_view data,
                                  const std::string& label) {
  const std::string tmp = name + ".tmp";
  const std::string tmp_label = label + ".tmp";
  // A temp file left by a crash, or a symlink planted in its place, is removed, not followed.
  if (::unlinkat(dir_fd, tmp.c_str(), 0) != 0 && errno != ENOENT)
    return "cannot remove the old " + tmp_label + ": " + errnoText(errno);
  phase("before_temp", label);
  Fd fd(::openat(dir_fd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644));
  if (fd.fd < 0) return "cannot create " + tmp_label + ": " + errnoText(errno);
  // In two halves, so that a test can stop the process with half a temp file on disk.
  const size_t half = data.size() / 2;
  size_t written = 0;
  std::string e = writeAll(fd.fd, data.substr(0, half), written);
  if (e.empty()) {
    phase("mid_write", label);
    e = writeAll(fd.fd, data.substr(half), written);
  }
  if (!e.empty()) {
    ::unlinkat(dir_fd, tmp.c_str(), 0);
    return "cannot write " + tmp_label + ": " + e;
  }
  phase("before_fsync", label);
  if (syncFd(fd.fd) != 0) {
    const std::string err = errnoText(errno);
    ::unlinkat(dir_fd, tmp.c_str(), 0);
    return "cannot flush " + tmp_label + ": " + err;
  }
  const int closed = ::close(fd.fd);
  fd.fd = -1;
  if (closed != 0) {
    const std::string err = errnoText(errno);
    ::unlinkat(dir_fd, tmp.c_str(), 0);
    return "cannot flush " + tmp_label + ": " + err;
  }
  phase("before_rename", label);
  // rename replaces a symlink at `name` itself; it never writes through it.
  if (renameAt(dir_fd, tmp.c_str(), name.c_str()) != 0) {
    const std::string err = errnoText(errno);
    ::unlinkat(dir_fd, tmp.c_str(), 0);
    return "cannot rename " + tmp_label + " to " + label + ": " + err;
  }
  phase("after_rename", label);
  if (syncFd(dir_fd) != 0) return "cannot flush the folder of " + label + ": " + errnoText(errno);
  return {};
}

std::string writeFileAtomically(const std::filesystem::path& path, std::string_view data) {
  const std::string dir = path.has_parent_path() ? path.parent_path().string() : ".";
  Fd dfd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dfd.fd < 0) return "cannot open the folder of " + path.string() + ": " + errnoText(errno);
  return writeFileAtomicallyAt(dfd.fd, path.filename().string(), data, path.string());
}

int openFolderBeneath(int root_fd, const std::filesystem::path& relative, bool create,
                      std::string& error) {
  int fd = ::dup(root_fd);
  if (fd < 0) {
    error = errnoText(errno);
    return -1;
  }
  std::filesystem::path done;
  for (const auto& part : relative) {
    const std::string name = part.string();
    if (name.empty() || name == ".") continue;
    done /= part;
    if (name == "..") {
      ::close(fd);
      error = "'" + relative.string() + "' leaves its folder";
      return -1;
    }
    if (create && ::mkdirat(fd, name.c_str(), 0755) != 0 && errno != EEXIST) {
      error = "cannot make the folder '" + done.string() + "': " + errnoText(errno);
      ::close(fd);
      return -1;
    }
    const int next = ::openat(fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const int e = errno;
    ::close(fd);
    if (next < 0) {
      error = e == ELOOP || e == ENOTDIR
                  ? "'" + done.string() +
                        "' is a symbolic link or not a folder; nothing is written through it"
                  : "cannot open the folder '" + done.string() + "': " + errnoText(e);
      return -1;
    }
    fd = next;
  }
  return fd;
}

std::string writeFileBeneath(const std::filesystem::path& root, const std::string& relative,
                             std::string_view data) {
  const std::filesystem::path rel(relative);
  Fd root_fd(::open(root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (root_fd.fd < 0) return "cannot open the folder " + root.string() + ": " + errnoText(errno);
  std::string error;
  Fd dir(openFolderBeneath(root_fd.fd, rel.parent_path(), true, error));
  if (dir.fd < 0) return error;
  return writeFileAtomicallyAt(dir.fd, rel.filename().string(), data, (root / rel).string());
}

bool readWholeFile(const std::filesystem::path& path, std::string& data, std::uintmax_t max_bytes) {
  return readInputFile(path, max_bytes, data).empty();
}

AppendLog::~AppendLog() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendLog::adopt(int fd, std::uintmax_t size, std::string label) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  bytes_ = size;
  label_ = std::move(label);
  error_.clear();
}

std::string AppendLog::append(std::string_view line) {
  if (!error_.empty()) return error_;
  if (fd_ < 0) return error_ = "cannot write " + label_ + ": it is not open";
  std::string whole;
  whole.reserve(line.size() + 1);
  whole.append(line);
  whole.push_back('\n');
  size_t written = 0;
  if (std::string e = writeAll(fd_, whole, written); !e.empty()) {
    error_ = "cannot write " + label_ + ": " + e;
    // Cut the torn line back off, so the file ends with the last whole line.
    if (written > 0 && ::ftruncate(fd_, static_cast<off_t>(bytes_)) != 0)
      error_ += "; nor cut its torn last line: " + errnoText(errno);
    return error_;
  }
  bytes_ += whole.size();
  return {};
}

std::string AppendLog::sync() {
  if (!error_.empty()) return error_;
  if (syncFd(fd_) != 0) error_ = "cannot flush " + label_ + ": " + errnoText(errno);
  return error_;
}

}  // namespace skygraph
