// The 1-sigma ellipse of a 2x2 covariance: its semi-axes are the square roots of the
// eigenvalues, along the eigenvectors.
#pragma once

#include <array>

namespace skygraph::app {

struct EllipseAxes {
  double major = 0.0;  // semi-axis lengths, major >= minor >= 0
  double minor = 0.0;
  double angle = 0.0;  // of the major axis from +x, radians, counter-clockwise
};

// Row-major covariance; the off-diagonal entries are averaged, so slight asymmetry from
// numerics is harmless. Negative eigenvalues (not a covariance) are clamped to 0.
EllipseAxes covarianceEllipse(const std::array<double, 4>& covariance);

}  // namespace skygraph::app
