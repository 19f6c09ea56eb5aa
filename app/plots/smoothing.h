// The smoothing TensorBoard applies to scalar curves, so that a curve here reads the same as one
// exported from there. Plain EMA starts at 0 and drags the first points towards it; dividing by
// (1 - w^t) removes that bias, so a constant input gives a constant curve from the first point.
#pragma once

#include <vector>

namespace skygraph::app {

// Incremental form, for curves that grow one point at a time: push() is O(1).
// Non-finite values are passed through and do not disturb the average, as in TensorBoard.
class DebiasedEma {
 public:
  explicit DebiasedEma(double weight = 0.0) : weight_(weight) {}

  double weight() const { return weight_; }
  void reset() { last_ = 0.0; count_ = 0; debias_ = 1.0; }
  double push(double value);

 private:
  double weight_;
  double last_ = 0.0;
  int count_ = 0;
  double debias_ = 1.0;  // w^count, kept as a running product to avoid pow() per point
};

// w in [0, 1); w = 0 returns the input unchanged.
std::vector<double> debiasedEma(const std::vector<double>& values, double w);

}  // namespace skygraph::app
