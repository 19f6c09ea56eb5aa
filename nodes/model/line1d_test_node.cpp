#include "nodes/model/line1d_test_node.h"

#include <cmath>

namespace skygraph {

std::vector<ConfigProblem> Line1DModelTest::configure() {
  if (!(x_min() < x_max())) return {{"x_max", "must be above x_min"}};
  return {};
}

void Line1DModelTest::onControlStep(const StepInfo&) {
  x_[0] = x_min() + (x_max() - x_min()) * rng().uniform();
  x_next_[0] = dynamics(x_[0]);
  transition.emit({&x_, nullptr, 0, 0.0, &x_next_, nullptr, false, 0.0});
  if (++drawn_ % samples() != 0) return;
  rms.emit(testError(*model.get(), bfs.get()));
  end.emit({"finished"});
}

double Line1DModelTest::testError(model::FeatureDynamics& m, const bf::NGnet& net) const {
  Eigen::VectorXd x(1), phi, phi_true, phi_pred;
  double sum = 0;
  long n = 0;
  // Counted in steps, so that x_max itself is a test state despite rounding.
  const long steps = std::lround((x_max() - x_min()) / test_step());
  for (long i = 0; i <= steps; ++i, ++n) {
    x[0] = x_min() + static_cast<double>(i) * test_step();
    net.features(x, phi);
    Eigen::VectorXd x_next(1);
    x_next[0] = dynamics(x[0]);
    net.features(x_next, phi_true);
    m.predict(x, phi, 0, phi_pred);
    sum += (phi_pred - phi_true).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(n));
}

}  // namespace skygraph
