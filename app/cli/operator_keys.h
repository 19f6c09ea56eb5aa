// The operator's keys of a run on a real robot, read from the terminal: "e" ends the episode,
// "x" is the emergency stop (torque off at once, the run stopped with a checkpoint). Only when
// stdin is a terminal and only once a robot node on a port has armed them
// (engine/run/operator_controls.h); other runs keep the terminal as it is.
#pragma once

#include <atomic>
#include <iosfwd>
#include <thread>

namespace skygraph {

class OperatorKeys {
 public:
  // Does nothing unless stdin is a terminal.
  explicit OperatorKeys(std::ostream& err);
  // Gives the terminal back its settings.
  ~OperatorKeys();
  OperatorKeys(const OperatorKeys&) = delete;
  OperatorKeys& operator=(const OperatorKeys&) = delete;

 private:
  void loop();

  std::ostream& err_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace skygraph
