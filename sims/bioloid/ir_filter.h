// The low-pass filtered IR distance d_IR and velocity v_IR of thesis section 2.4.3, as SkyAI's
// Bioloid environment computes them: second-order low-pass filters (cutoff 0.5 Hz, Q 0.8) at the
// control cycle, the first on the raw distance, the second on the distance's decrease per second.
#pragma once

#include <optional>

#include "sims/humanoid/humanoid_model.h"

namespace skygraph::bioloid {

class IRFilter {
 public:
  explicit IRFilter(double cutoff_hz = 0.5, double q = 0.8);
  // A new episode: d_IR starts at the first reading and v_IR at rest, so no transient appears.
  void reset(double first_distance);
  // One control cycle of length dt: d_IR(t) = LPF(d(t)), v_IR(t) = LPF(-(d_IR(t) - d_IR(t - dt)) /
  // dt). The filters are designed for the dt of the first cycle after a reset (the loop's), so
  // the robot node needs no copy of the loop's cycle.
  void update(double distance, double dt);
  double distance() const { return d_ir_; }
  double velocity() const { return v_ir_; }

 private:
  double cutoff_hz_, q_;
  double dt_ = 0;
  std::optional<humanoid::LowPass2> distance_lpf_, velocity_lpf_;
  double d_ir_ = 0, v_ir_ = 0;
};

}  // namespace skygraph::bioloid
