#include "nodes/fa/wire_fitting.h"

#include <gtest/gtest.h>

#include "tests/support/vectors.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

namespace skygraph::fa {
namespace {

constexpr double kEps = 1e-12;

using test::vec;

Eigen::VectorXd uniformVector(std::mt19937& rng, Eigen::Index n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) x(i) = d(rng);
  return x;
}

// K = 4 features, M = 2, 5 wires, random theta and U; phi positive and summing to 1 like NGnet's.
struct RandomSetup {
  explicit RandomSetup(unsigned seed, double smoothing) : rng(seed) {
    std::vector<Eigen::VectorXd> u;
    for (int i = 0; i < 5; ++i) u.push_back(uniformVector(rng, 2, -1, 1));
    wf = std::make_unique<WireFitting>(4, u, smoothing);
    for (int i = 0; i < 5; ++i) wf->theta(i) = uniformVector(rng, 4, -1, 1);
    phi = uniformVector(rng, 4, 0.1, 1);
    phi /= phi.sum();
  }
  int argmaxWire() const {
    Eigen::VectorXd q;
    wf->choiceValues(phi, q);
    int m = 0;
    q.maxCoeff(&m);
    return m;
  }
  std::mt19937 rng;
  std::unique_ptr<WireFitting> wf;
  Eigen::VectorXd phi;
};

TEST(WireFitting, TwoWiresByHand) {
  WireFitting wf(1, {vec({0.0}), vec({1.0})}, 0.1);
  wf.theta(0)(0) = 1;
  wf.theta(1)(0) = 2;
  const Eigen::VectorXd phi = vec({1.0});
  const Eigen::VectorXd u = vec({0.25});
  // q = (1, 2); d_1 = 0.25^2 + 0.1 (2 - 1) = 0.1625 = 13/80, d_2 = 0.75^2 + 0 = 9/16;
  // Q = (80/13 * 1 + 16/9 * 2) / (80/13 + 16/9) = 1136/928 = 71/58.
  EXPECT_NEAR(wf.value(phi, {0, &u}), 71.0 / 58.0, kEps);
  EXPECT_NEAR(wf.maxValue(phi), 2.0, kEps);
  Eigen::VectorXd q;
  wf.choiceValues(phi, q);
  EXPECT_TRUE(q.isApprox(vec({1, 2})));
}

TEST(WireFitting, ChoiceActionIsTheWiresU) {
  WireFitting wf(3, {vec({0.0, 1.0}), vec({-1.0, 0.5})});
  EXPECT_EQ(wf.actionDimension(), 2);
  EXPECT_EQ(wf.choiceCount(), 2);
  EXPECT_FALSE(wf.isLinear());
  Eigen::VectorXd u;
  wf.choiceAction(1, u);
  EXPECT_TRUE(u.isApprox(vec({-1.0, 0.5})));
  EXPECT_THROW(wf.choiceAction(2, u), std::out_of_range);
}

TEST(WireFitting, DefaultSmoothingIsTheThesisC) {
  WireFitting wf(1, {vec({0.0})});
  EXPECT_EQ(wf.smoothing(), 0.001);
}

TEST(WireFitting, ZeroDistanceGivesThatWiresValueExactly) {
  WireFitting wf(1, {vec({0.0, 0.0}), vec({1.0, 0.0}), vec({0.0, 1.0})}, 0.001);
  wf.theta(0)(0) = 0.3;
  wf.theta(1)(0) = 0.9;
  wf.theta(2)(0) = -0.2;
  const Eigen::VectorXd phi = vec({1.0});
  // u = U_1, the argmax wire: d_1 = 0, and the limit of eq. 2.6 is q_1.
  EXPECT_EQ(wf.value(phi, {1}), 0.9);
  const Eigen::VectorXd u1 = wf.controlVector(1);
  EXPECT_EQ(wf.value(phi, {-1, &u1}), 0.9);
  // The limit is continuous: a hair away from U_1, Q is within O(d_1) of q_1.
  const Eigen::VectorXd near = u1 + vec({1e-7, 0});
  EXPECT_NEAR(wf.value(phi, {-1, &near}), 0.9, 1e-12);
  EXPECT_LT(wf.value(phi, {-1, &near}), 0.9);
  // u = U_0 of a lower wire: d_0 = C (0.9 - 0.3) > 0, so Q is strictly between.
  const double q0 = wf.value(phi, {0});
  EXPECT_GT(q0, 0.3);
  EXPECT_LT(q0, 0.9);
}

TEST(WireFitting, ZeroDistanceTiesAverageWhenCIsZero) {
  // With C = 0 two wires at the same U both have d = 0 there; the limit weighs them equally.
  WireFitting wf(1, {vec({0.5}), vec({0.5}), vec({-1.0})}, 0.0);
  wf.theta(0)(0) = 1.0;
  wf.theta(1)(0) = 3.0;
  wf.theta(2)(0) = 10.0;
  const Eigen::VectorXd phi = vec({1.0});
  EXPECT_EQ(wf.value(phi, {0}), 2.0);
}

TEST(WireFitting, MaxOverActionsIsTheMaxWire) {
  for (unsigned seed : {1u, 2u, 3u}) {
    RandomSetup s(seed, 0.001);
    const int m = s.argmaxWire();
    const double v = s.wf->maxValue(s.phi);
    EXPECT_EQ(s.wf->value(s.phi, {m}), v);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::VectorXd u = uniformVector(s.rng, 2, -1.5, 1.5);
      EXPECT_LE(s.wf->value(s.phi, {-1, &u}), v + kEps);
    }
    for (int i = 0; i < 5; ++i) {
      if (i != m) {
        EXPECT_LT(s.wf->value(s.phi, {i}), v);
      }
    }
  }
}

// Central differences of Q(x, u) w.r.t. every parameter, u held fixed.
Eigen::VectorXd numericGradient(WireFitting& wf, const Eigen::VectorXd& phi,
                                const Eigen::VectorXd& u) {
  constexpr double h = 1e-6;
  Eigen::VectorXd g(wf.parameterSize());
  for (Eigen::Index p = 0; p < g.size(); ++p) {
    const double keep = wf.parameters()(p);
    wf.parameters()(p) = keep + h;
    const double plus = wf.value(phi, {-1, &u});
    wf.parameters()(p) = keep - h;
    const double minus = wf.value(phi, {-1, &u});
    wf.parameters()(p) = keep;
    g(p) = (plus - minus) / (2 * h);
  }
  return g;
}

void expectGradientMatches(WireFitting& wf, const Eigen::VectorXd& phi, const Eigen::VectorXd& u,
                           const char* what) {
  Eigen::VectorXd analytic = Eigen::VectorXd::Zero(wf.parameterSize());
  wf.addGradient(phi, {-1, &u}, 1.0, analytic);
  const Eigen::VectorXd numeric = numericGradient(wf, phi, u);
  for (Eigen::Index p = 0; p < analytic.size(); ++p)
    EXPECT_NEAR(analytic(p), numeric(p), 1e-6 * std::max(1.0, std::abs(numeric(p))))
        << what << ", parameter " << p;
}

TEST(WireFitting, GradientMatchesCentralDifferences) {
  for (double c : {0.001, 0.5}) {
    for (unsigned seed : {11u, 12u, 13u, 14u}) {
      RandomSetup s(seed, c);
      const int m = s.argmaxWire();
      const int other = (m + 1) % 5;
      const Eigen::VectorXd generic = uniformVector(s.rng, 2, -1, 1);
      const Eigen::VectorXd at_other = s.wf->controlVector(other);
      // d_m = 0 here: the limit branch, whose gradient is phi in theta_m and 0 elsewhere.
      const Eigen::VectorXd at_max = s.wf->controlVector(m);
      expectGradientMatches(*s.wf, s.phi, generic, "generic u");
      expectGradientMatches(*s.wf, s.phi, at_other, "u = U of a lower wire");
      expectGradientMatches(*s.wf, s.phi, at_max, "u = U of the max wire");
    }
  }
}

TEST(WireFitting, GradientLayoutAndScale) {
  RandomSetup s(21, 0.001);
  const int m = s.argmaxWire();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(s.wf->parameterSize());
  s.wf->addGradient(s.phi, {m}, 3.0, g);
  // Layout (theta_1, U_1, theta_2, U_2, ...): stride K + M = 6.
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(30);
  expected.segment(m * 6, 4) = 3.0 * s.phi;
  EXPECT_TRUE(g.isApprox(expected, kEps)) << g.transpose();
}

// SkyAI's clip: every element of grad Q to [-c, c] before the scale (the step size times the
// TD error, or 1 for a trace), so grad Q is the central-difference-checked one, clipped.
TEST(WireFitting, GradientClipBoundsEveryElementBeforeTheScale) {
  for (unsigned seed : {31u, 32u}) {
    RandomSetup s(seed, 0.001);
    // Close to a lower wire's U, where its U gradient (1 / d) is large.
    const int other = (s.argmaxWire() + 1) % 5;
    const Eigen::VectorXd u = s.wf->controlVector(other) + test::vec({0.003, -0.002});
    Eigen::VectorXd raw = Eigen::VectorXd::Zero(s.wf->parameterSize());
    s.wf->addGradient(s.phi, {-1, &u}, 1.0, raw);
    const double c = 0.2;
    ASSERT_GT(raw.cwiseAbs().maxCoeff(), c) << "the case must need the clip";
    s.wf->setGradientClip(c);
    for (double scale : {1.0, -2.5}) {
      Eigen::VectorXd clipped = Eigen::VectorXd::Zero(s.wf->parameterSize());
      s.wf->addGradient(s.phi, {-1, &u}, scale, clipped);
      for (Eigen::Index p = 0; p < raw.size(); ++p)
        EXPECT_NEAR(clipped(p), scale * std::clamp(raw(p), -c, c), 1e-12) << p;
    }
    // At the max wire (d = 0) the gradient is phi in its theta: clipped the same way.
    const Eigen::VectorXd at_max = s.wf->controlVector(s.argmaxWire());
    Eigen::VectorXd g = Eigen::VectorXd::Zero(s.wf->parameterSize());
    s.wf->addGradient(s.phi, {-1, &at_max}, 1.0, g);
    const Eigen::VectorXd expected = s.phi.cwiseMin(c);
    EXPECT_TRUE(g.segment(s.argmaxWire() * 6, 4).isApprox(expected, 1e-12));
    EXPECT_GT(s.phi.maxCoeff(), c) << "phi itself is clipped here";
  }
}

TEST(WireFitting, ConstraintHookRunsForEveryWireAfterUpdate) {
  WireFitting wf(2, {vec({0.0, 0.0}), vec({1.0, 0.0}), vec({0.0, 1.0})});
  const Eigen::VectorXd centers[] = {vec({0.0, 0.0}), vec({1.0, 0.0}), vec({0.0, 1.0})};
  std::vector<int> calls;
  // A box of half-width 0.1 around each initial U_i, the grid constraint of section 2.2.2.
  wf.setConstraint([&](int wire, Eigen::Ref<Eigen::VectorXd> u_i) {
    calls.push_back(wire);
    u_i = u_i.array().max(centers[wire].array() - 0.1).min(centers[wire].array() + 0.1).matrix();
  });
  wf.parameters().setConstant(5.0);
  wf.afterUpdate();
  EXPECT_EQ(calls, (std::vector<int>{0, 1, 2}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(wf.controlVector(i).isApprox(centers[i] + Eigen::VectorXd::Constant(2, 0.1))) << i;
    EXPECT_TRUE(wf.theta(i).isApprox(vec({5.0, 5.0}))) << i;
  }
}

TEST(WireFitting, RejectsBadConstruction) {
  EXPECT_THROW(WireFitting(0, {vec({0.0})}), std::invalid_argument);
  EXPECT_THROW(WireFitting(2, {}), std::invalid_argument);
  EXPECT_THROW(WireFitting(2, {Eigen::VectorXd()}), std::invalid_argument);
  EXPECT_THROW(WireFitting(2, {vec({0.0}), vec({0.0, 1.0})}), std::invalid_argument);
  EXPECT_THROW(WireFitting(2, {vec({0.0})}, -1.0), std::invalid_argument);
  EXPECT_THROW(WireFitting(2, {vec({0.0})}, NAN), std::invalid_argument);
  WireFitting wf(2, {vec({0.0}), vec({1.0})});
  const Eigen::VectorXd bad_u = vec({0.0, 0.0});
  EXPECT_THROW(wf.value(vec({0.5, 0.5}), {-1, &bad_u}), std::invalid_argument);
  EXPECT_THROW(wf.value(vec({0.5, 0.5}), {2}), std::out_of_range);
  EXPECT_THROW(wf.value(vec({0.5}), {0}), std::invalid_argument);
}


}  // namespace
}  // namespace skygraph::fa
