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
  // --backend: "first-order" (servos that move straight to their goal; the driver's tests) or
  // "spider" (the ODE King Spider, with --clock, --wall-distance and --stepper).
  std::string backend = "first-order";
  bool lockstep = false;
  double wall_distance = 1.0;
  bool quick_step = true;
};

// Empty on success, else what is wrong, naming the option.
std::string parseProgramOptions(const std::vector<std::string>& args, ProgramOptions& out);

}  // namespace skygraph::busim
