#include "nodes/fa/selection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skygraph::fa {
namespace {

// max_i values(i); Boltzmann weights are taken relative to it so that exp never overflows.
double checkedMax(const Eigen::Ref<const Eigen::VectorXd>& values, double tau) {
  if (values.size() == 0) throw std::invalid_argument("Boltzmann selection: no values");
  if (std::isnan(tau)) throw std::invalid_argument("Boltzmann selection: tau is NaN");
  double best = values(0);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (std::isnan(values(i)))
      throw std::invalid_argument("Boltzmann selection: value " + std::to_string(i) + " is NaN");
    best = std::max(best, values(i));
  }
  return best;
}

// With an infinite max, exp((v - max)/tau) is NaN for the maxima; the limit is greedy.
bool greedy(double tau, double best) {
  return tau <= 0 || std::isinf(best);
}

// exp((v - max)/tau) in (0, 1]; an infinitely worse value gets 0 even at tau = inf.
double weight(double v, double best, double tau) {
  const double z = v - best;
  if (z == 0) return 1;
  if (std::isinf(z)) return 0;
  return std::exp(z / tau);
}

}  // namespace

void boltzmannProbabilities(Eigen::Ref<const Eigen::VectorXd> values, double tau,
                            Eigen::VectorXd& probabilities) {
  const double best = checkedMax(values, tau);
  if (probabilities.size() != values.size()) probabilities.resize(values.size());
  if (greedy(tau, best)) {
    for (Eigen::Index i = 0; i < values.size(); ++i) probabilities(i) = values(i) == best;
  } else {
    for (Eigen::Index i = 0; i < values.size(); ++i)
      probabilities(i) = weight(values(i), best, tau);
  }
  probabilities /= probabilities.sum();
}

int boltzmannSelect(Eigen::Ref<const Eigen::VectorXd> values, double tau, UniformRef uniform) {
  const double best = checkedMax(values, tau);
  const double draw = uniform();
  const auto n = static_cast<int>(values.size());
  if (greedy(tau, best)) {
    int ties = 0;
    for (int i = 0; i < n; ++i) ties += values(i) == best;
    int k = std::clamp(static_cast<int>(draw * ties), 0, ties - 1);
    for (int i = 0; i < n; ++i)
      if (values(i) == best && k-- == 0) return i;
  }
  // The max has weight 1, so the sum is >= 1 and the walk below ends on a positive weight.
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += weight(values(i), best, tau);
  const double target = draw * sum;
  double cumulative = 0;
  int last_positive = 0;
  for (int i = 0; i < n; ++i) {
    const double w = weight(values(i), best, tau);
    if (w == 0) continue;
    cumulative += w;
    last_positive = i;
    if (target < cumulative) return i;
  }
  return last_positive;  // target == sum after rounding
}

}  // namespace skygraph::fa
