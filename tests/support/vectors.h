// Writing small vectors in tests: vec({1, 2, 3}).
#pragma once

#include <Eigen/Core>
#include <initializer_list>

namespace skygraph::test {

inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x(i++) = e;
  return x;
}

}  // namespace skygraph::test
