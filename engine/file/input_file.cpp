#include "engine/file/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace skygraph {

namespace {

std::string readOpened(int fd, std::uintmax_t max_bytes, std::string& text) {
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return std::string("cannot read the file: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "cannot read the file: it is not a regular file";
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes)
    return "file too large (" + std::to_string(size) + " bytes; the limit is " +
           std::to_string(max_bytes) + ")";
  std::string data;
  data.resize(static_cast<size_t>(size));
  size_t done = 0;
  // Read one byte past the size seen, so that a file that grows while read is still bounded.
  char probe = 0;
  for (;;) {
    char* at = done < data.size() ? data.data() + done : &probe;
    const size_t want = done < data.size() ? data.size() - done : 1;
    const ssize_t n = ::read(fd, at, want);
    if (n < 0) {
      if (errno == EINTR) continue;
      return std::string("cannot read the file: ") + std::strerror(errno);
    }
    if (n == 0) break;
    if (done >= data.size()) return "cannot read the file: it grew while it was read";
    done += static_cast<size_t>(n);
  }
  data.resize(done);
  text = std::move(data);
  return {};
}

std::string openError() {
  if (errno == ENOENT) return "cannot read the file: it does not exist";
  if (errno == ELOOP) return "cannot read the file: it is a symbolic link";
  return std::string("cannot read the file: ") + std::strerror(errno);
}

}  // namespace

std::string readInputFile(const std::filesystem::path& path, std::uintmax_t max_bytes,
                          std::string& text) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return openError();
  return readOpened(fd, max_bytes, text);
}

std::string readInputFileAt(int dir_fd, const std::string& name, std::uintmax_t max_bytes,
                            std::string& text) {
  const int fd =
      ::openat(dir_fd, name.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return openError();
  return readOpened(fd, max_bytes, text);
}

}  // namespace skygraph
