// skygraph-busim: the servo-bus simulator as a program (see sim_options.cpp for its options).
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "drivers/busim/bus_simulator.h"
#include "drivers/busim/sim_options.h"
#include "drivers/busim/spider_backend.h"

namespace {
skygraph::busim::BusSimulator* g_sim = nullptr;
void onSignal(int) {
  if (g_sim) g_sim->requestStop();
}

// Whole or not at all: a script waiting for the file never reads half a path.
bool writePathFile(const std::string& file, const std::string& path) {
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp);
    out << path << "\n";
    if (!out.flush()) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  return !ec;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace skygraph::busim;
  ProgramOptions o;
  if (const std::string e = parseProgramOptions({argv + 1, argv + argc}, o); !e.empty()) {
    std::cerr << "skygraph-busim: " << e << "\n\n" << kBusimUsage;
    return 2;
  }
  try {
    std::unique_ptr<ServoBackend> backend;
    if (o.backend == "spider") {
      SpiderBackendOptions so;
      so.clock = o.lockstep ? SimClock::kLockstep : SimClock::kReal;
      so.wall_distance = o.wall_distance;
      so.quick_step = o.quick_step;
      backend = std::make_unique<SpiderBackend>(so);
    }
    BusSimulator sim(o.sim, std::move(backend));
    if (o.log) sim.setLog([](const std::string& line) { std::cerr << line << "\n"; });
    g_sim = &sim;
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    if (!o.path_file.empty()) {
      if (!writePathFile(o.path_file, sim.slavePath())) {
        std::cerr << "skygraph-busim: cannot write " << o.path_file << "\n";
        return 3;
      }
    } else {
      std::cout << sim.slavePath() << std::endl;
    }
    sim.run();
    g_sim = nullptr;
    const SimStats s = sim.stats();
    std::cerr << "skygraph-busim: " << s.packets << " packets, " << s.replies << " replies, "
              << s.garbled_bytes << " bytes at a wrong baud rate\n";
  } catch (const std::exception& e) {
    std::cerr << "skygraph-busim: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
