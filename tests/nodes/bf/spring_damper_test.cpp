#include "nodes/bf/spring_damper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace skygraph::bf {
namespace {

UniformSource seeded(unsigned seed) {
  auto engine = std::make_shared<std::mt19937>(seed);
  return [engine] { return std::uniform_real_distribution<double>(0.0, 1.0)(*engine); };
}

SpringDamperSpec cube(int count, int dim, double lo, double hi) {
  SpringDamperSpec s;
  s.count = count;
  s.min = Eigen::VectorXd::Constant(dim, lo);
  s.max = Eigen::VectorXd::Constant(dim, hi);
  return s;
}

// HumanoidModel::jointRange (units of pi) of one joint of each coupled pair of the thesis's 5-DoF
// (q1, q3, q8, q9, q10) and 7-DoF (+ q2, q7) configurations.
SpringDamperSpec humanoidBox(int count, bool seven) {
  constexpr double kPi = std::numbers::pi;
  SpringDamperSpec s;
  s.count = count;
  s.min.resize(seven ? 7 : 5);
  s.max.resize(seven ? 7 : 5);
  if (seven) {
    s.min << -0.5, -0.99, -0.5, -0.5, -0.5, -0.78, -1;
    s.max << 0.99, 1.0 / 12, 0.5, 1.0 / 9, 0.5, 1.0 / 18, 1;
  } else {
    s.min << -0.5, -0.5, -0.5, -0.78, -1;
    s.max << 0.99, 0.5, 0.5, 1.0 / 18, 1;
  }
  s.min *= kPi;
  s.max *= kPi;
  return s;
}

struct Quality {
  double pair_overlap = 0;      // max over pairs of 2r - d
  double margin_intrusion = 0;  // max over centers/bounded dims of how far inside F_m r they reach
  double cover = 0;             // max over sample points of the distance to the nearest center
};

Quality measure(const SpringDamperSpec& s, const SpringDamperResult& r) {
  Quality q;
  q.pair_overlap = -std::numeric_limits<double>::infinity();
  q.margin_intrusion = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.centers.size(); ++i) {
    for (std::size_t j = i + 1; j < r.centers.size(); ++j) {
      q.pair_overlap =
          std::max(q.pair_overlap, 2 * r.radius - (r.centers[i] - r.centers[j]).norm());
    }
    for (Eigen::Index d = 0; d < s.min.size(); ++d) {
      if (s.min(d) == s.max(d)) continue;
      q.margin_intrusion = std::max(q.margin_intrusion,
                                    s.min(d) + s.margin * r.radius - r.centers[i](d));
      q.margin_intrusion = std::max(q.margin_intrusion,
                                    r.centers[i](d) - (s.max(d) - s.margin * r.radius));
    }
  }
  auto u = seeded(12345);
  Eigen::VectorXd x(s.min.size());
  for (int n = 0; n < 20000; ++n) {
    for (Eigen::Index d = 0; d < x.size(); ++d) x(d) = s.min(d) + u() * (s.max(d) - s.min(d));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& c : r.centers) best = std::min(best, (x - c).squaredNorm());
    q.cover = std::max(q.cover, std::sqrt(best));
  }
  return q;
}

// Largest r allowed by volume: with overlap at most p, the balls of radius r - p/2 are disjoint,
// and their centers lie within F_m r - p of the box, so K of them fit in a box of side
// w + 2(1 - F_m) r + p.
double volumeBound(const SpringDamperSpec& s, double p) {
  const double n = static_cast<double>(s.min.size());
  const double unit = std::pow(std::numbers::pi, n / 2) / std::tgamma(n / 2 + 1);
  const auto fits = [&](double r) {
    double box = 1;
    for (Eigen::Index d = 0; d < s.min.size(); ++d) {
      box *= (s.max(d) - s.min(d)) + 2 * (1 - s.margin) * r + p;
    }
    return s.count * unit * std::pow(r - p / 2, n) <= box;
  };
  double lo = p / 2;
  double hi = 1.0;
  while (fits(hi)) hi *= 2;
  for (int i = 0; i < 100; ++i) (fits(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

// At convergence |f_r| < tol m_r / dt and |v_r| < tol, so line 25-26 give the deepest overlap
// f_ri / K_sp within this.
double overlapSlack(const SpringDamperSpec& s) {
  return s.tolerance * (s.radius_mass / s.time_step + s.radius_damping) / s.spring;
}
double overlapBound(const SpringDamperSpec& s) {
  return s.radius_force / s.spring + overlapSlack(s);
}

// Converged: nothing overlaps or intrudes deeper than the bound, and the deepest one is at it.
void expectEquilibrium(const SpringDamperSpec& s, const Quality& q) {
  EXPECT_LE(q.pair_overlap, overlapBound(s));
  EXPECT_LE(q.margin_intrusion, overlapBound(s));
  EXPECT_GE(std::max(q.pair_overlap, q.margin_intrusion),
            s.radius_force / s.spring - overlapSlack(s));
}

// Algorithm 6 line by line with the full pair loop, to check the neighbour-list version.
SpringDamperResult reference(const SpringDamperSpec& s, const UniformSource& uniform, int steps,
                             double r) {
  const Eigen::Index dim = s.min.size();
  const int k = s.count;
  std::vector<Eigen::VectorXd> p(k, Eigen::VectorXd(dim)), v(k, Eigen::VectorXd::Zero(dim)),
      f(k, Eigen::VectorXd(dim));
  for (auto& pi : p) {
    for (Eigen::Index d = 0; d < dim; ++d) pi(d) = s.min(d) + uniform() * (s.max(d) - s.min(d));
  }
  double v_r = 0;
  for (int it = 0; it < steps; ++it) {
    double f_r = 0;
    for (auto& fi : f) fi.setZero();
    for (int i1 = 0; i1 < k; ++i1) {
      for (int i2 = i1 + 1; i2 < k; ++i2) {
        const double dist = (p[i2] - p[i1]).norm();
        if (dist < 2 * r) {
          const Eigen::VectorXd force = s.spring * (2 * r - dist) / dist * (p[i2] - p[i1]);
          f[i1] -= force;
          f[i2] += force;
          f_r = std::max(f_r, s.spring * (2 * r - dist));
        }
      }
      for (Eigen::Index d = 0; d < dim; ++d) {
        if (s.min(d) == s.max(d)) continue;
        double g = s.spring * ((s.min(d) + s.margin * r) - p[i1](d));
        if (g > 0) {
          f[i1](d) += g;
          f_r = std::max(f_r, g);
        }
        g = s.spring * (p[i1](d) - (s.max(d) - s.margin * r));
        if (g > 0) {
          f[i1](d) -= g;
          f_r = std::max(f_r, g);
        }
      }
      f[i1] -= s.sphere_damping * v[i1];
    }
    f_r = s.radius_force - f_r;
    f_r -= s.radius_damping * v_r;
    r += s.time_step * v_r;
    v_r += s.time_step * f_r / s.radius_mass;
    for (int i = 0; i < k; ++i) {
      p[i] += s.time_step * v[i];
      v[i] += s.time_step * f[i] / s.sphere_mass;
    }
    if (r < 0) r = 0;
  }
  return {r, p, steps, false};
}

TEST(SpringDamper, MatchesAlgorithm6LineByLine) {
  SpringDamperSpec s = cube(40, 3, -1, 1);
  s.initial_radius = 0.45;  // starts compressed, so many pairs enter and leave contact
  s.max_iterations = 400;
  s.tolerance = 1e-12;  // never met: both run exactly 400 steps
  const SpringDamperResult got = springDamperAllocation(s, seeded(7));
  const SpringDamperResult want = reference(s, seeded(7), 400, 0.45);
  ASSERT_FALSE(got.converged);
  EXPECT_EQ(got.iterations, 400);
  EXPECT_NEAR(got.radius, want.radius, 1e-12);
  for (int i = 0; i < s.count; ++i) {
    EXPECT_LT((got.centers[i] - want.centers[i]).cwiseAbs().maxCoeff(), 1e-12) << "sphere " << i;
  }
}

// Three iterations of algorithm 6 worked by hand: K = 2 on [0, 1], r = 0.3, centers drawn at 0.4
// and 0.6, the default constants (K_sp 1, F_m 0.2, f_ri 0.1, D_r 10, D_s 2, m 5, dt 0.1). Each
// iteration moves r and p by their velocities before the velocities change (lines 25-28).
// 1: d = 0.2 < 2r: the spring 1 (0.6 - 0.2) / 0.2 * 0.2 = 0.4 pushes them apart, no margin is
//    reached (0.06 < p < 0.94); f_r = 0.1 - 0.4 = -0.3. r stays 0.3, v_r = 0.1 (-0.3) / 5 =
//    -0.006; the centers stay, v = -+0.4 * 0.1 / 5 = -+0.008.
// 2: the spring again 0.4, less damping 2 * 0.008: f = -+0.384; f_r = -0.3 - 10 (-0.006) = -0.24.
//    r = 0.3 - 0.0006 = 0.2994, v_r = -0.006 - 0.0048 = -0.0108; p = 0.3992 and 0.6008,
//    v = -+(0.008 + 0.00768) = -+0.01568.
// 3: d = 0.2016, 2r = 0.5988: the spring 0.3972, f = -+(0.3972 - 0.03136); f_r = 0.1 - 0.3972
//    + 0.108 = -0.1892. r = 0.2994 - 0.00108 = 0.29832, p = 0.3992 -+ 0.001568 = 0.397632 and
//    0.602368.
TEST(SpringDamper, ThreeIterationsByHand) {
  SpringDamperSpec s = cube(2, 1, 0, 1);
  s.initial_radius = 0.3;
  s.max_iterations = 3;
  s.tolerance = 1e-12;
  std::vector<double> draws = {0.4, 0.6};
  size_t next = 0;
  const SpringDamperResult r = springDamperAllocation(s, [&] { return draws.at(next++); });
  EXPECT_EQ(r.iterations, 3);
  EXPECT_NEAR(r.radius, 0.29832, 1e-15);
  ASSERT_EQ(r.centers.size(), 2u);
  EXPECT_NEAR(r.centers[0](0), 0.397632, 1e-15);
  EXPECT_NEAR(r.centers[1](0), 0.602368, 1e-15);
}

TEST(SpringDamper, FillsASquareWith25) {
  SpringDamperSpec s = cube(25, 2, -1, 1);
  s.tolerance = 1e-5;
  const SpringDamperResult r = springDamperAllocation(s, seeded(1));
  ASSERT_TRUE(r.converged);
  EXPECT_LT(r.iterations, 10000);  // seeds 1-6: 2155-7021
  ASSERT_EQ(r.centers.size(), 25u);
  const Quality q = measure(s, r);
  // Seeds 1-6: pair overlap 0.0899-0.0906, intrusion 0.09997-0.10001 (2r = 0.566).
  expectEquilibrium(s, q);
  // Seeds 1-6: r / bound 0.806-0.812, cover / r 1.25-1.27.
  EXPECT_GE(r.radius, 0.78 * volumeBound(s, overlapBound(s)));
  EXPECT_LE(q.cover, 1.35 * r.radius);
}

TEST(SpringDamper, Fills5DCubeWith300) {
  const SpringDamperSpec s = cube(300, 5, -1, 1);
  const SpringDamperResult r = springDamperAllocation(s, seeded(1));
  ASSERT_TRUE(r.converged);  // seeds 1-4: 12240-23719 iterations
  const Quality q = measure(s, r);
  // Seeds 1-4: pair overlap 0.064-0.077, intrusion 0.0998-0.1003 (2r = 0.93).
  expectEquilibrium(s, q);
  // Seeds 1-4: r / bound 0.515-0.523, cover / r 1.61-1.64.
  EXPECT_GE(r.radius, 0.49 * volumeBound(s, overlapBound(s)));
  EXPECT_LE(q.cover, 1.75 * r.radius);
}

TEST(SpringDamper, Humanoid5DoF300) {
  const SpringDamperSpec s = humanoidBox(300, false);
  const SpringDamperResult r = springDamperAllocation(s, seeded(1));
  ASSERT_TRUE(r.converged);  // seeds 1-4: 19120-28350 iterations, 0.3-0.5 s
  const Quality q = measure(s, r);
  expectEquilibrium(s, q);
  // Seeds 1-4: r 0.860-0.873, r / bound 0.545-0.553, cover / r 1.65-1.78.
  EXPECT_GE(r.radius, 0.52 * volumeBound(s, overlapBound(s)));
  EXPECT_LE(q.cover, 1.9 * r.radius);
}

TEST(SpringDamper, Humanoid7DoF600) {
  // Still creeping after 50000 iterations (max speed ~4e-3), but r changes < 2% after 10000.
  SpringDamperSpec s = humanoidBox(600, true);
  s.max_iterations = 10000;
  const SpringDamperResult r = springDamperAllocation(s, seeded(1));
  EXPECT_EQ(r.iterations, 10000);
  const Quality q = measure(s, r);
  // Measured: pair overlap 0.0853, intrusion 0.09997, r 1.0505, r / bound 0.408, cover / r 1.76.
  EXPECT_LE(q.pair_overlap, s.radius_force / s.spring + 0.01);
  EXPECT_LE(q.margin_intrusion, s.radius_force / s.spring + 0.01);
  EXPECT_GE(r.radius, 0.38 * volumeBound(s, overlapBound(s)));
  EXPECT_LE(q.cover, 1.9 * r.radius);
}

TEST(SpringDamper, SameSeedSameResult) {
  SpringDamperSpec s = cube(60, 3, -1, 2);
  s.max_iterations = 2000;
  const SpringDamperResult a = springDamperAllocation(s, seeded(3));
  const SpringDamperResult b = springDamperAllocation(s, seeded(3));
  const SpringDamperResult c = springDamperAllocation(s, seeded(4));
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(a.centers.size(), b.centers.size());
  for (std::size_t i = 0; i < a.centers.size(); ++i) EXPECT_EQ(a.centers[i], b.centers[i]);
  EXPECT_NE(a.centers[0], c.centers[0]);
}

TEST(SpringDamper, FlatDimensionKeepsItsCoordinate) {
  SpringDamperSpec s = cube(30, 3, -1, 1);
  s.min(1) = 0.25;
  s.max(1) = 0.25;
  s.tolerance = 1e-4;
  const SpringDamperResult r = springDamperAllocation(s, seeded(5));
  ASSERT_TRUE(r.converged);
  for (const auto& c : r.centers) EXPECT_EQ(c(1), 0.25);
  // The other two dimensions still spread like the 2-D case.
  const Quality q = measure(s, r);
  expectEquilibrium(s, q);
}

TEST(SpringDamper, GaussiansFollowEqA1A2) {
  SpringDamperSpec s = cube(20, 2, -1, 1);
  const SpringDamperResult r = springDamperAllocation(s, seeded(2));
  const auto bfs = springDamperGaussians(r, s.sigma_factor);
  ASSERT_EQ(bfs.size(), r.centers.size());
  const double var = (0.6 * r.radius) * (0.6 * r.radius);
  for (std::size_t k = 0; k < bfs.size(); ++k) {
    EXPECT_EQ(bfs[k].mu, r.centers[k]);
    EXPECT_TRUE(bfs[k].sigma.isApprox(var * Eigen::Matrix2d::Identity(), 1e-15));
  }
  EXPECT_TRUE(validate(bfs).empty());
  EXPECT_NO_THROW(NGnet{bfs});
  EXPECT_THROW(springDamperGaussians(r, 0.0), std::invalid_argument);
  EXPECT_THROW(springDamperGaussians(SpringDamperResult{}, 0.6), std::invalid_argument);
}

void expectThrowMentioning(const SpringDamperSpec& s, const std::string& what,
                           const UniformSource& u = seeded(1)) {
  try {
    springDamperAllocation(s, u);
    ADD_FAILURE() << "no throw, expected: " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(SpringDamper, BadInputsThrow) {
  const SpringDamperSpec good = cube(10, 2, -1, 1);
  SpringDamperSpec s = good;
  s.count = 0;
  expectThrowMentioning(s, "count");
  s = good;
  s.max.resize(3);
  expectThrowMentioning(s, "same size");
  s = good;
  s.max(1) = -2;
  expectThrowMentioning(s, "max < min in dimension 1");
  s = good;
  s.min(0) = std::numeric_limits<double>::quiet_NaN();
  expectThrowMentioning(s, "dimension 0 is not finite");
  s = good;
  s.max(1) = std::numeric_limits<double>::infinity();
  expectThrowMentioning(s, "dimension 1 is not finite");
  s = cube(10, 2, 0.5, 0.5);
  expectThrowMentioning(s, "min == max");
  s = good;
  s.spring = 0;
  expectThrowMentioning(s, "K_sp");
  s = good;
  s.margin = -1;
  expectThrowMentioning(s, "F_m");
  s = good;
  s.radius_force = std::numeric_limits<double>::quiet_NaN();
  expectThrowMentioning(s, "f_ri");
  s = good;
  s.radius_damping = 0;
  expectThrowMentioning(s, "D_r");
  s = good;
  s.sphere_damping = 0;
  expectThrowMentioning(s, "D_s");
  s = good;
  s.radius_mass = 0;
  expectThrowMentioning(s, "m_r");
  s = good;
  s.sphere_mass = 0;
  expectThrowMentioning(s, "m_s");
  s = good;
  s.time_step = 0;
  expectThrowMentioning(s, "dt");
  s = good;
  s.sigma_factor = 0;
  expectThrowMentioning(s, "F_Sigma");
  s = good;
  s.tolerance = 0;
  expectThrowMentioning(s, "tolerance");
  s = good;
  s.max_iterations = 0;
  expectThrowMentioning(s, "max_iterations");
  s = good;
  s.initial_radius = -1;
  expectThrowMentioning(s, "initial_radius");
  expectThrowMentioning(good, "outside [0,1]", [] { return 1.5; });
}

TEST(SpringDamper, CoincidentStartStaysFinite) {
  // A constant source puts every center at one point, where line 10 would divide by 0.
  SpringDamperSpec s = cube(5, 2, -1, 1);
  s.max_iterations = 3000;
  const SpringDamperResult r = springDamperAllocation(s, [] { return 0.5; });
  EXPECT_TRUE(std::isfinite(r.radius));
  EXPECT_GT(r.radius, 0.0);
  for (const auto& c : r.centers) EXPECT_TRUE(c.allFinite());
  for (std::size_t i = 1; i < r.centers.size(); ++i) {
    EXPECT_GT((r.centers[i] - r.centers[0]).norm(), r.radius);
  }
}

}  // namespace
}  // namespace skygraph::bf
