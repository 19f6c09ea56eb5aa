// bench_bioloid: one BioloidML control cycle over the pty at 1,000,000 baud (one SYNC_WRITE of
// 18 goals, 18 present-position reads, one AX-S1 read), against skygraph-busim's simulator on a
// thread of this process. Prints time per cycle, bytes on the wire, and what those bytes take on
// a real 1,000,000 baud line (10 bits a byte), where the pty takes none. Then the same cycle
// every 0.1 s against the ODE King Spider on the real clock (SpiderBackend): how closely its
// simulation keeps the wall clock, and the cycle's time with physics running beside it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <thread>

#include "drivers/busim/bus_simulator.h"
#include "drivers/busim/spider_backend.h"
#include "drivers/dynamixel/bus.h"

using namespace skygraph;

// The control cycle every 0.1 s for `seconds` against the ODE spider on the real clock.
int spiderRealClock(double seconds) {
  busim::SpiderBackendOptions o;
  o.clock = busim::SimClock::kReal;
  auto backend = std::make_unique<busim::SpiderBackend>(o);
  busim::SpiderBackend* spider = backend.get();
  busim::BusSimulator sim({}, std::move(backend));
  sim.start();
  dynamixel::BusOptions bo;
  bo.timeout_ms = 100;
  dynamixel::Bus bus(sim.slavePath(), 1000000, bo);
  std::vector<std::uint8_t> ids;
  std::vector<dynamixel::Goal> start;
  for (int id = 1; id <= 18; ++id) {
    ids.push_back(static_cast<std::uint8_t>(id));
    start.push_back({static_cast<std::uint8_t>(id), id == 1 ? -M_PI / 9 : id == 2 ? M_PI / 9 : 0, 0});
  }
  bus.syncWriteGoals(start);
  bus.send(dynamixel::writeData(dynamixel::kBroadcastId, 24, {1}));
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double sim0 = spider->simulatedTime();
  const int n = static_cast<int>(seconds / 0.1);
  std::vector<double> ms;
  auto deadline = t0;
  for (int c = 0; c < n; ++c) {
    std::vector<dynamixel::Goal> goals = start;
    for (auto& g : goals) g.angle += 0.2 * std::sin(0.5 * c + g.id);
    const auto c0 = Clock::now();
    bus.syncWriteGoals(goals);
    bus.readPresentPositions(ids);
    bus.readIr();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - c0).count());
    deadline += std::chrono::milliseconds(100);
    std::this_thread::sleep_until(deadline);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double simulated = spider->simulatedTime() - sim0;
  const busim::ClockStats cs = spider->clockStats();
  std::sort(ms.begin(), ms.end());
  std::printf("the ODE King Spider on the real clock (skygraph-busim --backend spider):\n");
  std::printf("  %d cycles of 0.1 s: %.3f s simulated in %.3f s of wall time (%.2f%%)\n", n,
              simulated, wall, 100 * simulated / wall);
  std::printf("  the physics' largest lag behind the wall clock: %.1f ms; backlog dropped: %.3f s\n",
              1000 * cs.max_lag, cs.dropped);
  std::printf("  time per cycle over the pty: median %.3f ms, max %.3f ms\n", ms[ms.size() / 2],
              ms.back());
  return 0;
}

int main(int argc, char** argv) {
  int cycles = 500;
  double spider_seconds = 20;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cycles") == 0 && i + 1 < argc) {
      cycles = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--spider-seconds") == 0 && i + 1 < argc) {
      spider_seconds = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_bioloid [--cycles N] [--spider-seconds S]\n");
      return 2;
    }
  }
  if (cycles < 1 || !(spider_seconds >= 0.5)) {
    std::fprintf(stderr, "bench_bioloid: --cycles needs a number >= 1, --spider-seconds >= 0.5\n");
    return 2;
  }
  constexpr int kBaud = 1000000;
  busim::SimOptions so;
  so.baud = kBaud;
  busim::BusSimulator sim(so);
  sim.start();
  dynamixel::BusOptions bo;
  bo.timeout_ms = 100;  // a busy machine's stall is timed, not taken for a missing servo
  dynamixel::Bus bus(sim.slavePath(), kBaud, bo);
  std::vector<std::uint8_t> ids;
  for (int id = 1; id <= 18; ++id) ids.push_back(static_cast<std::uint8_t>(id));
  for (auto id : ids) bus.setTorque(id, true);

  std::vector<double> ms;
  std::size_t sent = 0, received = 0;
  using Clock = std::chrono::steady_clock;
  for (int c = 0; c < cycles; ++c) {
    std::vector<dynamixel::Goal> goals;
    for (auto id : ids) goals.push_back({id, 0.3 * std::sin(0.1 * c + id), 0});
    const auto s0 = bus.stats();
    const auto t0 = Clock::now();
    bus.syncWriteGoals(goals);
    const auto positions = bus.readPresentPositions(ids);
    const auto ir = bus.readIr();
    const auto t1 = Clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    sent = bus.stats().bytes_sent - s0.bytes_sent;
    received = bus.stats().bytes_received - s0.bytes_received;
    if (positions.size() != ids.size() || ir.center <= 0) {
      std::fprintf(stderr, "bench_bioloid: a cycle read nothing\n");
      return 3;
    }
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double q) { return sorted[static_cast<std::size_t>(q * (sorted.size() - 1))]; };
  const double wire_ms = (sent + received) * 10.0 / kBaud * 1000;
  std::printf("bench_bioloid: %d cycles at %d baud over %s\n", cycles, kBaud,
              sim.slavePath().c_str());
  std::printf(
      "  per cycle: 1 SYNC_WRITE (18 goals), 18 READ_DATA (present position), 1 READ_DATA (AX-S1 "
      "IR)\n");
  std::printf(
      "  time per cycle over the pty: median %.3f ms, 95th percentile %.3f ms, max %.3f ms\n",
      pct(0.5), pct(0.95), sorted.back());
  std::printf("  bytes on the wire per cycle: %zu sent, %zu received, %zu in all\n", sent, received,
              sent + received);
  std::printf(
      "  the same bytes on a real %d baud line: %.2f ms (10 bits a byte), plus the 19\n"
      "  replies' return delays: none at return delay time 0, 9.5 ms at the AX-12's\n"
      "  factory 250 (2 us a unit)\n",
      kBaud, wire_ms);
  // Milliseconds of a 100 ms cycle are its per cent.
  std::printf("  the control cycle is 100 ms: the pty cycle takes %.2f%% of it (median)\n",
              pct(0.5));
  std::printf("  retries %zu, failures %zu\n", bus.stats().retries, bus.stats().failures);
  return spiderRealClock(spider_seconds);
}
