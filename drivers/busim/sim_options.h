// skygraph-busim's command line: which servos and sensor answer, at what baud, with what faults.
#pragma once

#include <string>
#include <vector>

#include "drivers/busim/bus_simulator.h"

namespace skygraph::busim {

extern const char* kBusimUsage;

struct ProgramOptions {
  SimOptions sim;
  std::string path_file;  // write the slave's path here instead of printing it
  bool log = false;
};

// Empty on success, else what is wrong, naming the option.
std::string parseProgramOptions(const std::vector<std::string>& args, ProgramOptions& out);

}  // namespace skygraph::busim
