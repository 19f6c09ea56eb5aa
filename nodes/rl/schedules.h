// Per-episode schedules of section 4.5.1: alpha = alpha_0 exp(-delta_alpha N_eps) for Q(lambda)
// and tau = tau_0 exp(-delta_tau N_eps) for Boltzmann selection, N_eps the episode number.
#pragma once

#include <algorithm>
#include <cmath>

namespace skygraph::rl {

// x_0 exp(-delta n), never below floor. Chapter 6 floors the step size,
// alpha = max(0.05, 0.3 exp(-0.002 N_eps)); SkyAI floors both (AlphaMin, TauMin).
inline double exponentialDecay(double x0, double delta, long episode, double floor = 0.0) {
  return std::max(floor, x0 * std::exp(-delta * static_cast<double>(episode)));
}

inline double stepSize(double alpha0, double delta_alpha, long episode, double floor = 0.0) {
  return exponentialDecay(alpha0, delta_alpha, episode, floor);
}

inline double temperature(double tau0, double delta_tau, long episode, double floor = 0.0) {
  return exponentialDecay(tau0, delta_tau, episode, floor);
}

}  // namespace skygraph::rl
