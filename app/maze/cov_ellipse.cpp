#include "app/maze/cov_ellipse.h"

#include <algorithm>
#include <cmath>

namespace skygraph::app {

EllipseAxes covarianceEllipse(const std::array<double, 4>& c) {
  const double a = c[0];
  const double b = 0.5 * (c[1] + c[2]);
  const double d = c[3];
  const double mid = 0.5 * (a + d);
  const double half = std::hypot(0.5 * (a - d), b);
  EllipseAxes e;
  e.major = std::sqrt(std::max(0.0, mid + half));
  e.minor = std::sqrt(std::max(0.0, mid - half));
  e.angle = 0.5 * std::atan2(2.0 * b, a - d);
  return e;
}

}  // namespace skygraph::app
