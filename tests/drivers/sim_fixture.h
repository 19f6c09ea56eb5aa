// A bus simulator on its own thread in the test's process, and a clock for the wall bounds.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

#include "drivers/busim/bus_simulator.h"
#include "drivers/dynamixel/bus.h"

namespace skygraph::test {

struct RunningSim {
  explicit RunningSim(busim::SimOptions o = {}) : sim(std::move(o)) { sim.start(); }
  busim::BusSimulator sim;
  const std::string& path() const { return sim.slavePath(); }
};

// Short timeouts, so that a fault's error comes in well under a second, but long enough for a
// busy machine's scheduling.
inline dynamixel::BusOptions fastBus() {
  dynamixel::BusOptions o;
  o.timeout_ms = 40;
  o.retries = 2;
  return o;
}

// For tests that count retries: a timeout no stall of a busy machine reaches, so that every
// retry is the fault's.
inline dynamixel::BusOptions patientBus() {
  dynamixel::BusOptions o = fastBus();
  o.timeout_ms = 200;
  return o;
}

class Stopwatch {
 public:
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace skygraph::test
