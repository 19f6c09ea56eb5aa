#include "engine/sweep/run_transfer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "engine/run/atomic_file.h"

namespace skygraph {

namespace fs = std::filesystem;

namespace {

bool isLog(const std::string& name) { return name == "episodes.csv" || name == "events.jsonl"; }

bool isEpisodeCheckpoint(const std::string& name) {
  return name.rfind("checkpoints/episode-", 0) == 0 && name.size() > 25 &&
         name.substr(name.size() - 5) == ".json";
}

// A name from another rank: plain components beneath the run directory only.
bool isSafeName(const std::string& name) {
  if (name.empty() || name.front() == '/') return false;
  for (const auto& part : fs::path(name))
    if (part == ".." || part == "." || part.empty()) return false;
  return true;
}

// The run's files, relative names, sorted (so checkpoints come oldest first).
std::vector<std::string> listFiles(const fs::path& dir, std::string& error) {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    const std::string name = fs::relative(it->path(), dir, ec).generic_string();
    if (name == "run.lock" || (name.size() > 4 && name.substr(name.size() - 4) == ".tmp")) continue;
    names.push_back(name);
  }
  if (ec) error = "cannot list " + dir.string() + ": " + ec.message();
  std::sort(names.begin(), names.end());
  return names;
}

void putUint64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint64_t getUint64(std::string_view in) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<unsigned char>(in[i])} << (8 * i);
  return v;
}

// Cuts the log at `offset` and writes `data` there, fsynced.
std::string writeLog(const fs::path& path, std::int64_t offset, const std::string& data) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot open " + path.string() + ": " + std::strerror(errno);
  std::string error;
  size_t written = 0;
  if (::ftruncate(fd, offset) != 0 || ::lseek(fd, offset, SEEK_SET) != offset)
    error = "cannot cut " + path.string() + ": " + std::strerror(errno);
  else if (std::string e = writeAll(fd, data, written); !e.empty())
    error = "cannot write " + path.string() + ": " + e;
  else if (syncFd(fd) != 0)
    error = "cannot fsync " + path.string() + ": " + std::strerror(errno);
  ::close(fd);
  return error;
}

// `count` bytes from `from` on.
std::string readRange(const fs::path& path, std::uintmax_t from, std::uintmax_t count,
                      std::string& data) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return "cannot open " + path.string() + ": " + std::strerror(errno);
  data.assign(count, '\0');
  size_t got = 0;
  while (got < count) {
    const ssize_t n = ::pread(fd, data.data() + got, count - got, static_cast<off_t>(from + got));
    if (n <= 0) break;
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  if (got < count) return "cannot read " + path.string() + ": it is shorter than it was";
  return {};
}

}  // namespace

std::string packMessage(Json head, const RunFiles& files) {
  Json list = Json::array();
  for (const auto& f : files.files)
    list.push_back({{"name", f.name}, {"offset", f.offset}, {"size", f.data.size()}});
  head["files"] = list;
  if (files.list_checkpoints) head["checkpoints"] = files.checkpoints;
  const std::string text = head.dump();
  std::string out;
  putUint64(out, text.size());
  out += text;
  for (const auto& f : files.files) out += f.data;
  return out;
}

std::string unpackMessage(std::string_view bytes, Json& head, RunFiles& files) {
  if (bytes.size() < 8 || getUint64(bytes) > bytes.size() - 8) return "a message cut short";
  const std::uint64_t n = getUint64(bytes);
  head = Json::parse(bytes.substr(8, n), nullptr, false);
  if (!head.is_object() || !head.contains("files") || !head["files"].is_array())
    return "a message whose head is not the JSON of a message";
  files = RunFiles();
  size_t at = 8 + n;
  try {
    for (const Json& f : head["files"]) {
      RunFiles::File file;
      file.name = f.at("name").get<std::string>();
      file.offset = f.at("offset").get<std::int64_t>();
      const auto size = f.at("size").get<std::uint64_t>();
      if (!isSafeName(file.name)) return "a message naming the file '" + file.name + "'";
      if (file.offset < -1 || (file.offset >= 0 && !isLog(file.name)))
        return "a message with a bad offset for " + file.name;
      if (size > bytes.size() - at) return "a message cut short in " + file.name;
      file.data.assign(bytes.substr(at, size));
      at += size;
      files.files.push_back(std::move(file));
    }
    if (head.contains("checkpoints")) {
      files.list_checkpoints = true;
      files.checkpoints = head["checkpoints"].get<std::vector<std::string>>();
    }
  } catch (const Json::exception& e) {
    return std::string("a message with a bad list of files: ") + e.what();
  }
  if (at != bytes.size()) return "a message with bytes past its files";
  return {};
}

std::string readRunFiles(const fs::path& dir, RunFiles& files) {
  std::string error;
  for (const std::string& name : listFiles(dir, error)) {
    if (name.rfind("checkpoints/failed-", 0) == 0) continue;
    RunFiles::File f{name, -1, {}};
    if (!readWholeFile(dir / name, f.data)) return "cannot read " + (dir / name).string();
    files.files.push_back(std::move(f));
  }
  return error;
}

std::string applyRunFiles(const fs::path& dir, const RunFiles& files) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) return "cannot make " + dir.string() + ": " + ec.message();
  for (const auto& f : files.files)
    if (isLog(f.name))
      if (std::string e = writeLog(dir / f.name, std::max<std::int64_t>(f.offset, 0), f.data);
          !e.empty())
        return e;
  for (bool checkpoints : {false, true})
    for (const auto& f : files.files)
      if (!isLog(f.name) && isEpisodeCheckpoint(f.name) == checkpoints)
        if (std::string e = writeFileBeneath(dir, f.name, f.data); !e.empty()) return e;
  if (!files.list_checkpoints) return {};
  std::string error;
  for (const std::string& name : listFiles(dir, error))
    if (isEpisodeCheckpoint(name) &&
        std::find(files.checkpoints.begin(), files.checkpoints.end(), name) ==
            files.checkpoints.end())
      fs::remove(dir / name, ec);
  return error;
}

void RunFileTracker::markSent() {
  std::string error;
  for (const std::string& name : listFiles(dir_, error)) {
    if (isLog(name)) continue;
    std::error_code ec;
    const fs::path p = dir_ / name;
    whole_[name] = {fs::file_size(p, ec), fs::last_write_time(p, ec).time_since_epoch().count()};
  }
}

std::string RunFileTracker::changes(RunFiles& files) {
  std::string error;
  files = RunFiles();
  files.list_checkpoints = true;
  for (const std::string& name : listFiles(dir_, error)) {
    const fs::path p = dir_ / name;
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(p, ec);
    if (ec) continue;
    if (isEpisodeCheckpoint(name)) files.checkpoints.push_back(name);
    if (isLog(name)) {
      const bool known = logs_.count(name) > 0;
      std::uintmax_t& sent = logs_[name];
      if (size < sent) sent = 0;  // cut back: it goes whole
      if (known && size == sent) continue;
      RunFiles::File f{name, static_cast<std::int64_t>(sent), {}};
      if (std::string e = readRange(p, sent, size - sent, f.data); !e.empty()) return e;
      sent = size;
      files.files.push_back(std::move(f));
      continue;
    }
    const std::pair<std::uintmax_t, std::int64_t> state{
        size, fs::last_write_time(p, ec).time_since_epoch().count()};
    if (whole_.count(name) && whole_[name] == state) continue;
    RunFiles::File f{name, -1, {}};
    if (!readWholeFile(p, f.data)) return "cannot read " + p.string();
    whole_[name] = state;
    files.files.push_back(std::move(f));
  }
  return error;
}

}  // namespace skygraph
