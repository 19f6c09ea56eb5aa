// Boltzmann selection over choice values: actions of an LFA (eq. 2.5) or control wires of
// wire-fitting, WF-Boltzmann (eq. 2.8).
#pragma once

#include <Eigen/Core>
#include <concepts>
#include <memory>
#include <type_traits>

namespace skygraph::fa {

class UniformRef;

// A lambda or other functor returning U[0,1) draws.
template <class F>
concept UniformDraws = !std::same_as<std::remove_cvref_t<F>, UniformRef> && std::invocable<F&> &&
                       std::convertible_to<std::invoke_result_t<F&>, double>;

// Refers to a source of U[0,1) draws without owning it: an object pointer and a plain function,
// so passing one allocates nothing (unlike std::function). A parameter type only; it must not
// outlive what it refers to.
class UniformRef {
 public:
  template <UniformDraws F>
  UniformRef(F&& source) noexcept  // implicit, so that a lambda passes as is
      : object_(const_cast<void*>(static_cast<const void*>(std::addressof(source)))),
        draw_([](void* object) -> double {
          return (*static_cast<std::remove_reference_t<F>*>(object))();
        }) {}

  double operator()() const { return draw_(object_); }

 private:
  void* object_;
  double (*draw_)(void*);
};

// pi(i) of eqs. 2.5 / 2.8. tau <= 0 is the greedy policy, ties sharing equally.
// Resizes probabilities only when its size differs. Throws like boltzmannSelect.
void boltzmannProbabilities(Eigen::Ref<const Eigen::VectorXd> values, double tau,
                            Eigen::VectorXd& probabilities);

// An index drawn from pi(i) of eqs. 2.5 / 2.8; tau <= 0 picks a greedy index, ties at random.
// Calls uniform exactly once, whatever the values, so the random stream does not depend on them.
// Throws std::invalid_argument on no values, a NaN value or a NaN tau.
int boltzmannSelect(Eigen::Ref<const Eigen::VectorXd> values, double tau, UniformRef uniform);

}  // namespace skygraph::fa
