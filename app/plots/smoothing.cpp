#include "app/plots/smoothing.h"

#include <cmath>

namespace skygraph::app {

double DebiasedEma::push(double value) {
  if (!std::isfinite(value)) return value;
  last_ = weight_ * last_ + (1.0 - weight_) * value;
  ++count_;
  debias_ *= weight_;
  const double norm = 1.0 - debias_;
  return norm > 0.0 ? last_ / norm : value;
}

std::vector<double> debiasedEma(const std::vector<double>& values, double w) {
  DebiasedEma ema(w);
  std::vector<double> out;
  out.reserve(values.size());
  for (double v : values) out.push_back(ema.push(v));
  return out;
}

}  // namespace skygraph::app
