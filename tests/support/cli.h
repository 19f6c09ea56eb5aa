// Running the real skygraph-run binary from a test, as a user's shell would.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cctype>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/run_helpers.h"

namespace skygraph::test {

struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// A fresh folder named after `prefix` and the running test: ctest runs each test in a process
// of its own, side by side, so a folder shared by name between tests would be raced for.
inline std::filesystem::path freshDirOfThisTest(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = prefix + "-" + info->test_suite_name() + "-" + info->name();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '_';
  return freshDir(name);
}

// `env` is set for the binary only, as NAME=VALUE before a shell command.
inline CliResult runCli(const std::vector<std::string>& args,
                        const std::vector<std::pair<std::string, std::string>>& env = {}) {
  const auto dir = freshDirOfThisTest("cli");
  std::string cmd;
  for (const auto& [var, value] : env) cmd += var + "=" + shellQuote(value) + " ";
  cmd += shellQuote(SKYGRAPH_RUN_BINARY);
  for (const auto& a : args) cmd += " " + shellQuote(a);
  cmd += " </dev/null >" + shellQuote((dir / "out").string()) + " 2>" +
         shellQuote((dir / "err").string());
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(dir / "out");
  r.err = readText(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

// Ctrl-C to a process started by the test, then its exit code (-1 when it did not exit).
inline int interruptAndWait(pid_t pid) {
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace skygraph::test
