// `skygraph-run bus scan|torque off`: the servo bus for a human at a real robot.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace skygraph {

struct BusArgs {
  enum class Action { kScan, kTorqueOff } action = Action::kScan;
  std::string port;
  int baud = 1000000;
  int timeout_ms = 20;
  int first_id = 0;
  int last_id = 253;
};

// `args`: what follows "bus". Empty on success, else what is wrong, naming the argument.
std::string parseBusArgs(const std::vector<std::string>& args, BusArgs& out);

// 0 done; 2 the port cannot be opened; 3 no servo answered or a servo could not be read.
int runBus(const BusArgs& args, std::ostream& out, std::ostream& err);

}  // namespace skygraph
