// One random stream per module: xoshiro256++ seeded through splitmix64.
// Own generator and distributions (not <random>'s) so that a seed gives the same numbers on every
// standard library, and so that the whole state is four words to checkpoint.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace skygraph {

class Rng {
 public:
  using State = std::array<std::uint64_t, 4>;

  explicit Rng(std::uint64_t seed = 1) { seed64(seed); }
  // The stream of module `id` in a run with `run_seed`: independent of module order, so adding a
  // module at run time does not shift the others' numbers.
  static Rng forModule(std::uint64_t run_seed, std::string_view id);

  void seed64(std::uint64_t seed);
  std::uint64_t next();
  double uniform();                        // [0, 1)
  double uniform(double lo, double hi);    // [lo, hi)
  int uniformInt(int n);                   // 0 .. n-1, unbiased
  double normal();                         // standard normal, no cached second value

  const State& state() const { return s_; }
  void setState(const State& s) { s_ = s; }

 private:
  State s_{};
};

}  // namespace skygraph
