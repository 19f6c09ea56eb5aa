// The processes a sweep runs its runs in. Each worker is one `skygraph-run worker`, started once
// and handed runs one at a time over a pipe, so that a run of a few milliseconds costs no process
// start and no graph-library load; each run is still the `skygraph-run run` (or `resume`) of
// its arguments, in-process, with its stderr in the run's own log. A run that crashes takes
// only its worker with it: the sweep reports that run and starts a new worker.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace skygraph {

// The sweep's side of one worker.
class SweepWorker {
 public:
  // Starts `binary worker`; false (and `error`) when it cannot.
  bool start(const std::filesystem::path& binary, std::string& error);
  // Hands it a run: the arguments of `skygraph-run` after its name, and the log for its stderr.
  bool give(const std::vector<std::string>& args, const std::filesystem::path& log);
  // The descriptor to poll for its answer.
  int answerFd() const { return from_; }
  // After answerFd() is readable: true and the run's exit code once its answer is whole; false
  // with `dead` when the worker has gone (then `status` is its waitpid status).
  bool readAnswer(int& code, bool& dead, int& status);
  // Ctrl-C to the run it is running: it stops after its episode with a checkpoint.
  void interrupt() const;
  // Closes its input (it exits when it has none) and waits for it.
  void stop();
  pid_t pid() const { return pid_; }
  bool busy = false;

 private:
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
  std::string answer_;
};

// The worker's side: reads runs from `in_fd` until its end, runs each with `run` (with fd 2 and
// `err` going to the run's log, stdout discarded) and answers its exit code on `answer_fd`.
using RunCommand = std::function<int(const std::vector<std::string>& args, std::ostream& out,
                                     std::ostream& err)>;
int serveSweepWorker(int in_fd, int answer_fd, const RunCommand& run);

}  // namespace skygraph
