#include "engine/sweep/sweep_worker.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "engine/core/json_value.h"

namespace skygraph {

namespace {

bool writeAll(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

bool SweepWorker::start(const std::filesystem::path& binary, std::string& error) {
  int to[2], from[2];
  if (pipe2(to, O_CLOEXEC) != 0) {
    error = std::string("cannot make a pipe: ") + std::strerror(errno);
    return false;
  }
  if (pipe2(from, O_CLOEXEC) != 0) {
    error = std::string("cannot make a pipe: ") + std::strerror(errno);
    ::close(to[0]);
    ::close(to[1]);
    return false;
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    error = std::string("cannot start a process: ") + std::strerror(errno);
    for (int fd : {to[0], to[1], from[0], from[1]}) ::close(fd);
    return false;
  }
  if (pid == 0) {
    // A sweep killed outright takes its workers with it, so that no run goes on writing into
    // a directory that the next sweep resumes.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(1);
    dup2(to[0], 0);
    dup2(from[1], 1);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, 2);
    char name[] = "skygraph-run", command[] = "worker";
    char* argv[] = {name, command, nullptr};
    execv(binary.c_str(), argv);
    _exit(127);
  }
  ::close(to[0]);
  ::close(from[1]);
  pid_ = pid;
  to_ = to[1];
  from_ = from[0];
  answer_.clear();
  busy = false;
  return true;
}

bool SweepWorker::give(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const Json task = {{"args", args}, {"log", log.string()}};
  busy = writeAll(to_, task.dump() + "\n");
  return busy;
}

bool SweepWorker::readAnswer(int& code, bool& dead, int& status) {
  dead = false;
  char buf[256];
  const ssize_t n = ::read(from_, buf, sizeof buf);
  if (n < 0 && errno == EINTR) return false;
  if (n <= 0) {
    // Its end of the pipe closed: the worker is gone (a crash, a kill, or a failed start).
    status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(to_);
    ::close(from_);
    pid_ = -1;
    to_ = from_ = -1;
    busy = false;
    dead = true;
    return false;
  }
  answer_.append(buf, static_cast<size_t>(n));
  const size_t end = answer_.find('\n');
  if (end == std::string::npos) return false;
  code = std::atoi(answer_.c_str());
  answer_.erase(0, end + 1);
  busy = false;
  return true;
}

void SweepWorker::interrupt() const {
  if (pid_ > 0) kill(pid_, SIGINT);
}

void SweepWorker::stop() {
  if (pid_ <= 0) return;
  ::close(to_);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  ::close(from_);
  pid_ = -1;
  to_ = from_ = -1;
  busy = false;
}

int serveSweepWorker(int in_fd, int answer_fd, const RunCommand& run) {
  std::ostream discard(nullptr);
  std::string pending;
  for (;;) {
    // A Ctrl-C while waiting interrupts read(); the run it was meant for stops at its start.
    size_t end;
    while ((end = pending.find('\n')) == std::string::npos) {
      char buf[4096];
      const ssize_t n = ::read(in_fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return 0;  // the sweep has no more runs, or has gone
      pending.append(buf, static_cast<size_t>(n));
    }
    const Json task = Json::parse(pending.substr(0, end), nullptr, false);
    pending.erase(0, end + 1);
    if (!task.is_object() || !task.contains("args") || !task["args"].is_array() ||
        !task.contains("log") || !task["log"].is_string())
      return 2;  // not from a sweep: nothing to answer to
    std::vector<std::string> args;
    for (const Json& a : task["args"])
      if (a.is_string()) args.push_back(a.get<std::string>());
    const std::string log = task["log"].get<std::string>();
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const int saved = dup(2);
    if (fd >= 0) dup2(fd, 2);
    int result = 3;
    try {
      result = run(args, discard, std::cerr);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
    }
    std::cerr.flush();
    std::fflush(stderr);
    dup2(saved, 2);
    ::close(saved);
    if (fd >= 0) ::close(fd);
    if (!writeAll(answer_fd, std::to_string(result) + "\n")) return 0;
  }
}

}  // namespace skygraph
