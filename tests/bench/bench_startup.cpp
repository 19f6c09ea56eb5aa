// Start-up time of skygraph-run, as a shell sees it: each command run N times, the median and
// fastest wall time printed. A command that draws nothing should take under 10 ms; it took
// about 80 ms while OSMesa, and LLVM with it, was linked in. `render` loads OSMesa and pays it.
//   bench_startup [--runs N] [--binary PATH]
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace {

// Wall seconds of one run, its output thrown away; negative when it does not exit with 0.
double timeRun(const std::string& binary, const std::vector<std::string>& args) {
  std::vector<char*> argv{const_cast<char*>(binary.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, binary.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? s : -1;
}

// Prints the median and the fastest of `runs` runs; false when a run failed.
bool report(const std::string& binary, const std::vector<std::string>& args, int runs) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const double s = timeRun(binary, args);
    if (s < 0) {
      std::fprintf(stderr, "bench_startup: %s %s failed\n", binary.c_str(), args[0].c_str());
      return false;
    }
    ms.push_back(s * 1e3);
  }
  std::sort(ms.begin(), ms.end());
  std::string line;
  for (const auto& a : args) line += " " + std::filesystem::path(a).filename().string();
  std::printf("%-48s %6d %10.1f %10.1f\n", line.c_str(), runs, ms[ms.size() / 2], ms.front());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 21;
  std::string binary = SKYGRAPH_RUN_BINARY;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string name = argv[i];
    if (name == "--runs")
      runs = std::max(1, std::atoi(argv[i + 1]));
    else if (name == "--binary")
      binary = argv[i + 1];
  }
  const std::string source = SKYGRAPH_SOURCE_DIR;
  const std::string frames =
      (std::filesystem::temp_directory_path() / "bench_startup_frames").string();
  std::printf("%-48s %6s %10s %10s\n", "skygraph-run", "runs", "median ms", "fastest ms");
  bool ok = report(binary, {"--version"}, runs);
  ok = ok && report(binary, {"nodes"}, runs);
  ok = ok && report(binary, {"validate", source + "/graphs/maze2d/dcob.json"}, runs);
  // One 2 s episode of the standing humanoid, two frames drawn: mostly the simulation.
  ok = ok &&
       report(binary,
              {"render", source + "/graphs/humanoid/stand.json", "--fps", "1", "--frames", frames},
              std::max(1, runs / 7));
  std::filesystem::remove_all(frames);
  return ok ? 0 : 1;
}
