#include "sims/bioloid/ir_filter.h"

#include <stdexcept>

namespace skygraph::bioloid {

IRFilter::IRFilter(double cutoff_hz, double q) : cutoff_hz_(cutoff_hz), q_(q) {
  if (!(cutoff_hz > 0) || !(q > 0))
    throw std::invalid_argument("IRFilter: needs a cutoff > 0 and Q > 0");
}

void IRFilter::reset(double first_distance) {
  dt_ = 0;
  d_ir_ = first_distance;
  v_ir_ = 0.0;
}

void IRFilter::update(double distance, double dt) {
  if (dt != dt_) {
    if (!(dt > 0) || cutoff_hz_ >= 0.5 / dt)
      throw std::invalid_argument("IRFilter: the cutoff must be below half the control rate");
    dt_ = dt;
    distance_lpf_.emplace(cutoff_hz_, q_, dt);
    velocity_lpf_.emplace(cutoff_hz_, q_, dt);
    distance_lpf_->reset(d_ir_);
    velocity_lpf_->reset(v_ir_);
  }
  const double previous = d_ir_;
  d_ir_ = distance_lpf_->step(distance);
  // Moving towards the wall shortens the distance: a positive velocity is forward.
  v_ir_ = velocity_lpf_->step(-(d_ir_ - previous) / dt);
}

}  // namespace skygraph::bioloid
