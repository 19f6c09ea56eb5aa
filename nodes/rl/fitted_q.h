// Fitted Q iteration (Ernst, Geurts and Wehenkel 2005; thesis section 2.1.2) over a bounded
// memory of episodes, for its combination with Q(lambda): the learner stores each action's
// four-tuple F_n = (x_n, u_n, x_{n+1}, R_n), and every N_FQI episodes one iteration runs over the
// samples of the top N_smp episodes ranked by return.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "nodes/fa/action_value_function.h"

namespace skygraph::rl {

// F_n as features: phi(x_n), u_n, R_n and phi(x_{n+1}).
struct FourTuple {
  Eigen::VectorXd phi;       // phi(x_n)
  int action = -1;           // the action (LFA) or control wire (wire-fitting) index
  Eigen::VectorXd u;         // the continuous u_n (wire-fitting); empty when discrete
  double reward = 0;         // R_n
  Eigen::VectorXd phi_next;  // phi(x_{n+1}); unused when terminal
  bool terminal = false;     // x_{n+1} ended the episode: o_n = R_n
};

struct SampleEpisode {
  double total_return = 0;
  std::vector<FourTuple> samples;
};

// The episodes FQI learns from, best return first. At most `memory_episodes` episodes and
// `max_samples` four-tuples in all: when either is exceeded the lowest return goes first (among
// equal returns the older), so with memory_episodes >= N_smp the top N_smp episodes of the
// whole run are kept. The running episode counts towards max_samples; when it alone fills the
// memory, its later four-tuples are not kept. Dropped four-tuples are reused, so storing one
// allocates nothing once the memory is full.
class SampleMemory {
 public:
  // Throws std::invalid_argument unless memory_episodes >= 1 and max_samples >= 1.
  SampleMemory(int memory_episodes, long max_samples);

  // Stores F_n in the running episode; u null for a discrete action, phi_next null when
  // terminal. Returns false when the memory had no room for it.
  bool add(const Eigen::VectorXd& phi, int action, const Eigen::VectorXd* u, double reward,
           const Eigen::VectorXd* phi_next);
  // Ends the running episode with its return and ranks it.
  void endEpisode(double total_return);

  const std::vector<SampleEpisode>& episodes() const { return episodes_; }  // best first
  const SampleEpisode& running() const { return running_; }
  long sampleCount() const { return stored_ + static_cast<long>(running_.samples.size()); }
  int memoryEpisodes() const { return memory_episodes_; }
  long maxSamples() const { return max_samples_; }

  // For checkpoints: the ranked episodes and the running one, as episodes() and running() gave
  // them. Throws std::invalid_argument when they break the bounds or the ranking.
  void restore(std::vector<SampleEpisode> episodes, SampleEpisode running);

 private:
  void dropLowest();
  FourTuple takeSpare();

  int memory_episodes_;
  long max_samples_;
  std::vector<SampleEpisode> episodes_;
  SampleEpisode running_;
  long stored_ = 0;  // four-tuples in episodes_
  std::vector<FourTuple> spare_;
};

struct FQIConfig {
  double gamma = 0.9;   // the learner's discount
  double alpha = 0.05;  // section 7.2: a constant step size
  int n_smp = 10;       // N_smp: the episodes an iteration learns from (section 7.2)
  int passes = 1;       // sweeps of gradient descent over the training set per iteration
};

// What one iteration saw: its training set and the squared error of Q_{N-1} on it.
struct FQIResult {
  long samples = 0;
  double mean_squared_error = 0;  // mean of (o_n - Q_{N-1}(x_n, u_n))^2
};

// One iteration of fitted Q iteration trained by stochastic gradient descent on the least
// squares (eqs. 2.2-2.3).
class FittedQ {
 public:
  // Throws std::invalid_argument on a config outside its ranges (gamma and alpha in [0, 1],
  // n_smp and passes >= 1).
  FittedQ(fa::ActionValueFunction& q, FQIConfig config);

  const FQIConfig& config() const { return config_; }

  // Builds o_n = R_n + gamma max_u Q_{N-1}(x_{n+1}, u) (eq. 2.3; R_n when x_{n+1} is terminal)
  // for the four-tuples of the top N_smp episodes with theta frozen, then runs `passes` sweeps
  // over i_n = (x_n, u_n) in memory order of theta += alpha (o_n - Q(x_n, u_n)) grad Q(x_n, u_n).
  FQIResult iterate(const SampleMemory& memory);

 private:
  fa::ActionValueFunction& q_;
  FQIConfig config_;
  std::vector<double> targets_;  // o_n
  Eigen::VectorXd gradient_;
};

}  // namespace skygraph::rl
