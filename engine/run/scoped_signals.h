// Signal handlers for the length of a scope: installed on construction, the previous ones put
// back by reset() or on destruction (also when an exception leaves the scope). The sweeps use
// it for their Ctrl-C handling, so a sweep called from a program leaves that program's
// handlers as it found them.
#pragma once

#include <signal.h>

#include <initializer_list>
#include <utility>
#include <vector>

namespace skygraph {

class ScopedSignals {
 public:
  // `handler` may be SIG_IGN.
  ScopedSignals(void (*handler)(int), std::initializer_list<int> signals) {
    struct sigaction sa {};
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    for (int s : signals) {
      struct sigaction old {};
      sigaction(s, &sa, &old);
      old_.emplace_back(s, old);
    }
  }
  ~ScopedSignals() { reset(); }
  ScopedSignals(const ScopedSignals&) = delete;
  ScopedSignals& operator=(const ScopedSignals&) = delete;

  // Puts the previous handlers back now (once).
  void reset() {
    for (auto it = old_.rbegin(); it != old_.rend(); ++it) sigaction(it->first, &it->second, nullptr);
    old_.clear();
  }

 private:
  std::vector<std::pair<int, struct sigaction>> old_;
};

}  // namespace skygraph
