// The processes a test started and their children, read from /proc.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_helpers.h"

namespace skygraph::test {

// The live (not zombie) processes whose parent is `pid`.
inline std::vector<pid_t> childrenOf(pid_t pid) {
  std::vector<pid_t> kids;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    // "pid (comm) state ppid ...": the command may hold spaces, so read after its ')'.
    const std::string stat = readText(e.path() / "stat");
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    std::string state;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == pid && state != "Z") kids.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return kids;
}

}  // namespace skygraph::test
