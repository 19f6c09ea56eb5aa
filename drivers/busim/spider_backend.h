// The bus simulator's servos and AX-S1 backed by the ODE King Spider of sims/bioloid: goals
// and torque drive its servos, present positions, speed, load and temperature and the IR
// reading come from the simulation. The drivers depend on the engine only; this backend is the
// one place where the simulator program (skygraph-busim --backend spider) links sims.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "drivers/busim/servo_backend.h"
#include "sims/bioloid/spider_model.h"

namespace skygraph::busim {

enum class SimClock {
  kReal,      // the physics keeps the wall clock, on a thread of its own, as a robot would
  kLockstep,  // one control cycle passes per SYNC_WRITE of goals: fast and deterministic
};

struct SpiderBackendOptions {
  SimClock clock = SimClock::kReal;
  double cycle = 0.1;          // s, the lockstep's control cycle (the thesis's)
  double wall_distance = 1.0;  // m from the IR sensor to the wall at the start (the node's)
  double ir_range = 1.5;       // m, the sensor's clip range (the node's)
  bool quick_step = true;      // the shipped crawling graphs' stepper
};

// How well the real clock was kept, for bench_bioloid.
struct ClockStats {
  double wall = 0;       // s since the backend started
  double simulated = 0;  // s of physics stepped
  double max_lag = 0;    // s, the most the physics was behind the wall clock
  double dropped = 0;    // s of backlog dropped after stalls of over a second
};

class SpiderBackend : public ServoBackend {
 public:
  explicit SpiderBackend(SpiderBackendOptions options = {});
  ~SpiderBackend() override;

  void setTorque(int id, bool on) override;
  void setGoal(int id, double angle, double speed) override;
  ServoReading reading(int id) const override;
  IrDistances irDistances() const override;
  void advance(double) override {}  // the clock is this backend's own (SimClock)
  void goalsSynced() override;
  void placeAtStart() override;

  ClockStats clockStats() const;
  double simulatedTime() const;

 private:
  void stepLocked(double dt);
  void realClockLoop();

  SpiderBackendOptions options_;
  std::unique_ptr<bioloid::SpiderModel> model_;
  Eigen::VectorXd goals_;
  double temperature_[bioloid::kJointCount];
  double last_contact_ = -1e9;  // simulated time of the last touch of the wall
  double simulated_ = 0;
  ClockStats clock_;
  mutable std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread physics_;
};

}  // namespace skygraph::busim
