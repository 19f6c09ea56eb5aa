#include "nodes/bf/em_ngnet.h"

#include "nodes/bf/ngnet.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using skygraph::bf::EmNGnetData;
using skygraph::bf::EmNGnetResult;
using skygraph::bf::EmNGnetSpec;
using skygraph::bf::UniformSource;

constexpr double kPi = 3.14159265358979323846;

UniformSource uniformFrom(unsigned seed) {
  auto engine = std::make_shared<std::mt19937>(seed);
  return [engine] { return std::uniform_real_distribution<double>(0.0, 1.0)(*engine); };
}

// y = slope[p] x + offset[p] on piece p of [lo, hi] split into equal parts, plus noise.
EmNGnetData piecewise1d(int n, double lo, double hi, const std::vector<double>& slope,
                        const std::vector<double>& offset, double noise, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> ux(lo, hi);
  std::normal_distribution<double> nz(0.0, noise);
  EmNGnetData d;
  d.x.resize(n, 1);
  d.y.resize(n, 1);
  const int pieces = static_cast<int>(slope.size());
  for (int i = 0; i < n; ++i) {
    const double x = ux(g);
    const int p = std::clamp(static_cast<int>((x - lo) / (hi - lo) * pieces), 0, pieces - 1);
    d.x(i, 0) = x;
    d.y(i, 0) = slope[static_cast<std::size_t>(p)] * x + offset[static_cast<std::size_t>(p)] +
                nz(g);
  }
  return d;
}

// 2-D state, 1-D command: xdot = A1 [x; u] + b1 for x1 < 0, A2 [x; u] + b2 otherwise.
Eigen::VectorXd switched2d(const Eigen::Vector2d& x, double u) {
  Eigen::Vector3d xu(x(0), x(1), u);
  Eigen::Matrix<double, 2, 3> a;
  Eigen::Vector2d b;
  if (x(0) < 0.0) {
    a << -1.0, 0.5, 1.0, 0.2, -0.5, 0.0;
    b << 0.3, -0.2;
  } else {
    a << 1.5, -0.3, 0.0, -0.4, 0.8, 2.0;
    b << 0.3, -0.2;
  }
  return a * xu + b;
}

EmNGnetData switched2dData(int n, double noise, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> ux(-1.0, 1.0);
  std::normal_distribution<double> nz(0.0, noise);
  EmNGnetData d;
  d.x.resize(n, 2);
  d.u.resize(n, 1);
  d.y.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d x(ux(g), ux(g));
    const double u = ux(g);
    d.x.row(i) = x.transpose();
    d.u(i, 0) = u;
    d.y.row(i) = (switched2d(x, u) + Eigen::Vector2d(nz(g), nz(g))).transpose();
  }
  return d;
}

double rmse(const EmNGnetResult& r, const EmNGnetData& d) {
  double se = 0.0;
  for (Eigen::Index i = 0; i < d.x.rows(); ++i) {
    const Eigen::VectorXd u = d.u.cols() > 0 ? Eigen::VectorXd(d.u.row(i).transpose())
                                             : Eigen::VectorXd();
    se += (skygraph::bf::predict(r, d.x.row(i).transpose(), u) - d.y.row(i).transpose())
              .squaredNorm();
  }
  return std::sqrt(se / static_cast<double>(d.x.rows() * d.y.cols()));
}

// Largest relative decrease of the objective between consecutive E-steps of one phase.
double worstPhaseDecrease(const EmNGnetResult& r) {
  double worst = 0.0;
  for (std::size_t p = 0; p < r.phase_begin.size(); ++p) {
    const std::size_t end =
        p + 1 < r.phase_begin.size() ? r.phase_begin[p + 1] : r.objective.size();
    for (std::size_t t = r.phase_begin[p] + 1; t < end; ++t) {
      const double drop = (r.objective[t - 1] - r.objective[t]) / std::abs(r.objective[t]);
      worst = std::max(worst, drop);
    }
  }
  return worst;
}

// sum_i log sum_k (1/K) G(x_i; mu_k, Sigma_k) N(y_i; W_k xt_i, sigma_k^2 I), from the result.
double directLogLikelihood(const EmNGnetResult& r, const EmNGnetData& d) {
  const std::size_t k = r.bfs.size();
  const Eigen::Index dx = d.x.cols(), du = d.u.cols(), dy = d.y.cols();
  const double log2pi = std::log(2.0 * kPi);
  double ll = 0.0;
  for (Eigen::Index i = 0; i < d.x.rows(); ++i) {
    Eigen::VectorXd xt(dx + du + 1);
    xt.head(dx) = d.x.row(i).transpose();
    if (du > 0) xt.segment(dx, du) = d.u.row(i).transpose();
    xt(dx + du) = 1.0;
    Eigen::VectorXd lp(static_cast<Eigen::Index>(k));
    for (std::size_t j = 0; j < k; ++j) {
      const Eigen::LLT<Eigen::MatrixXd> llt(r.bfs[j].sigma);
      const Eigen::VectorXd z = llt.matrixL().solve(xt.head(dx) - r.bfs[j].mu);
      const double logdet = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
      const double s2 = r.sigma2(static_cast<Eigen::Index>(j));
      const double res = (d.y.row(i).transpose() - r.W[j] * xt).squaredNorm();
      lp(static_cast<Eigen::Index>(j)) =
          -std::log(static_cast<double>(k)) - 0.5 * (static_cast<double>(dx) * log2pi + logdet) -
          0.5 * z.squaredNorm() - 0.5 * static_cast<double>(dy) * std::log(2.0 * kPi * s2) -
          0.5 * res / s2;
    }
    const double m = lp.maxCoeff();
    ll += m + std::log((lp.array() - m).exp().sum());
  }
  return ll;
}

// The samples with |x_1| >= margin, away from the switch at x_1 = 0.
EmNGnetData awayFromSwitch(const EmNGnetData& d, double margin) {
  EmNGnetData out = d;
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < d.x.rows(); ++i) {
    if (std::abs(d.x(i, 0)) < margin) continue;
    out.x.row(m) = d.x.row(i);
    if (d.u.cols() > 0) out.u.row(m) = d.u.row(i);
    out.y.row(m) = d.y.row(i);
    ++m;
  }
  out.x.conservativeResize(m, Eigen::NoChange);
  if (d.u.cols() > 0) out.u.conservativeResize(m, Eigen::NoChange);
  out.y.conservativeResize(m, Eigen::NoChange);
  return out;
}

std::string thrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument thrown>";
}

TEST(EmNGnet, PiecewiseLinear1dFitsBothPieces) {
  // y = -2x + 0.5 for x < 0, 3x - 0.5 for x > 0: one unit each after one division.
  const EmNGnetData d = piecewise1d(2000, -1.0, 1.0, {-2.0, 3.0}, {0.5, -0.5}, 0.05, 1);
  EmNGnetSpec spec;
  spec.units = 2;
  spec.initial_units = 1;
  const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(3));
  ASSERT_EQ(r.bfs.size(), 2u);
  EXPECT_EQ(r.divisions, 1);
  const std::size_t left = r.bfs[0].mu(0) < r.bfs[1].mu(0) ? 0 : 1;
  const std::size_t right = 1 - left;
  // Measured: centers -0.490, 0.498; W [-1.997 0.504], [3.002 -0.501]; sigma 0.0508.
  EXPECT_NEAR(r.bfs[left].mu(0), -0.5, 0.05);
  EXPECT_NEAR(r.bfs[right].mu(0), 0.5, 0.05);
  EXPECT_NEAR(r.W[left](0, 0), -2.0, 0.05);
  EXPECT_NEAR(r.W[left](0, 1), 0.5, 0.05);
  EXPECT_NEAR(r.W[right](0, 0), 3.0, 0.05);
  EXPECT_NEAR(r.W[right](0, 1), -0.5, 0.05);
  EXPECT_NEAR(std::sqrt(r.sigma2(0)), 0.05, 0.01);
  EXPECT_NEAR(std::sqrt(r.sigma2(1)), 0.05, 0.01);
  // Noise-free test data. Measured RMSE 0.131 overall (the pieces jump by 1 at x = 0, which the
  // normalized Gaussians blend), 0.033 for |x| >= 0.2.
  const EmNGnetData test = piecewise1d(2000, -1.0, 1.0, {-2.0, 3.0}, {0.5, -0.5}, 0.0, 2);
  EXPECT_LT(rmse(r, test), 0.2);
  EXPECT_LT(rmse(r, awayFromSwitch(test, 0.2)), 0.05);
}

TEST(EmNGnet, EmNeverDecreasesObjectiveWithinPhase) {
  const EmNGnetData d = switched2dData(3000, 0.05, 4);
  for (double cutoff : {0.0, 1e-12}) {  // exact EM, and the default pruned E-/M-steps
    EmNGnetSpec spec;
    spec.units = 6;
    spec.initial_units = 2;
    spec.phase_iterations = 30;
    spec.weight_cutoff = cutoff;
    const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(5));
    ASSERT_EQ(r.bfs.size(), 6u);
    ASSERT_EQ(r.log_likelihood.size(), r.objective.size());
    ASSERT_GE(r.phase_begin.size(), 3u);  // several manipulation rounds (measured 5 phases)
    EXPECT_EQ(r.divisions, 4);
    // Measured: no decrease at all (0) for either cutoff, over ~120 E-steps.
    EXPECT_LE(worstPhaseDecrease(r), 1e-9) << "cutoff " << cutoff;
    // The last entry is the exact log-likelihood of the returned (caller-unit) parameters;
    // measured equal to 1e-12 relative.
    const double direct = directLogLikelihood(r, d);
    EXPECT_NEAR(r.log_likelihood.back(), direct, 1e-9 * std::abs(direct)) << "cutoff " << cutoff;
    EXPECT_LE(r.objective.back(), r.log_likelihood.back());
  }
}

TEST(EmNGnet, Switched2dWithCommandFits) {
  const EmNGnetData d = switched2dData(4000, 0.02, 6);
  EmNGnetSpec spec;
  spec.units = 4;
  spec.initial_units = 2;
  const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(7));
  ASSERT_EQ(r.bfs.size(), 4u);
  int left = 0;
  for (const auto& g : r.bfs) left += g.mu(0) < 0.0 ? 1 : 0;
  EXPECT_EQ(left, 2);  // measured centers (+-0.5, +-0.5): two on each side of the switch
  // Measured RMSE on noise-free data: 0.135 overall, 0.0214 for |x_1| >= 0.2.
  const EmNGnetData test = switched2dData(2000, 0.0, 8);
  EXPECT_LT(rmse(r, test), 0.2);
  EXPECT_LT(rmse(r, awayFromSwitch(test, 0.2)), 0.04);
}

// Three samples at x = 50 with y = 0, far from the data: a unit that takes them holds almost
// no weight and is deleted.
EmNGnetData withOutliers(EmNGnetData d) {
  const Eigen::Index n = d.x.rows();
  d.x.conservativeResize(n + 3, Eigen::NoChange);
  d.y.conservativeResize(n + 3, Eigen::NoChange);
  for (Eigen::Index i = 0; i < 3; ++i) {
    d.x.row(n + i).setConstant(50.0 + 0.01 * static_cast<double>(i));
    d.y.row(n + i).setZero();
  }
  return d;
}

TEST(EmNGnet, DividesToReachUnitCount) {
  // Four pieces on [-2, 2] but only two initial units.
  const std::vector<double> slope{2.0, -2.0, 2.0, -2.0}, offset{5.0, -1.0, -1.0, 3.0};
  const EmNGnetData d = piecewise1d(3000, -2.0, 2.0, slope, offset, 0.05, 9);
  EmNGnetSpec spec;
  spec.units = 4;
  spec.initial_units = 2;
  const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(10));
  ASSERT_EQ(r.bfs.size(), 4u);
  EXPECT_EQ(r.divisions, 2);
  EXPECT_EQ(r.deletions, 0);
  EXPECT_EQ(r.phase_begin.size(), 3u);  // one division per round: 2 -> 3 -> 4
  std::vector<double> centers;
  for (const auto& g : r.bfs) centers.push_back(g.mu(0));
  std::sort(centers.begin(), centers.end());
  // Measured: -1.510 -0.514 0.491 1.510, one per piece.
  const double expected[] = {-1.5, -0.5, 0.5, 1.5};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(centers[static_cast<std::size_t>(k)], expected[k], 0.1);
  // Measured RMSE 0.178 (the three jumps are blended).
  const EmNGnetData test = piecewise1d(3000, -2.0, 2.0, slope, offset, 0.0, 11);
  EXPECT_LT(rmse(r, test), 0.3);
}

TEST(EmNGnet, DeletesUnitWithAlmostNoData) {
  // Three outliers at x = 50: k-means++ all but surely gives them one of the 4 initial units,
  // which then holds 3 of 3003 samples (< 0.5%). It is deleted and the refill division goes to
  // the four pieces; the swap raises the objective, so it is kept.
  const std::vector<double> slope{2.0, -2.0, 2.0, -2.0}, offset{5.0, -1.0, -1.0, 3.0};
  const EmNGnetData d =
      withOutliers(piecewise1d(3000, -2.0, 2.0, slope, offset, 0.05, 12));
  for (unsigned seed : {13u, 14u, 15u}) {
    EmNGnetSpec spec;
    spec.units = 4;
    spec.deletion_threshold = 0.005;
    const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(seed));
    ASSERT_EQ(r.bfs.size(), 4u);
    EXPECT_GE(r.deletions, 1) << "seed " << seed;  // measured 1 deletion, 1 division
    EXPECT_EQ(r.divisions, r.deletions) << "seed " << seed;
    EXPECT_EQ(r.undone_swaps, 0) << "seed " << seed;
    // Measured smallest weight 736 (of 3003), all centers in [-1.5, 1.5].
    EXPECT_GE(r.weight.minCoeff(), spec.deletion_threshold * 3003.0) << "seed " << seed;
    for (const auto& g : r.bfs) EXPECT_LT(std::abs(g.mu(0)), 3.0) << "seed " << seed;
  }
}

TEST(EmNGnet, UselessSwapIsUndone) {
  // Two pieces, three units: after the outlier unit's deletion the refill division does not pay
  // for the outliers' worse fit, so the model from before the swap comes back (measured).
  const EmNGnetData d =
      withOutliers(piecewise1d(2000, -1.0, 1.0, {-2.0, 3.0}, {0.5, -0.5}, 0.05, 12));
  EmNGnetSpec spec;
  spec.units = 3;
  spec.deletion_threshold = 0.005;
  const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(13));
  ASSERT_EQ(r.bfs.size(), 3u);
  EXPECT_EQ(r.deletions, 1);
  EXPECT_EQ(r.undone_swaps, 1);
  EXPECT_NEAR(r.weight.minCoeff(), 3.0, 0.01);  // the outlier unit is back
}

TEST(EmNGnet, UnitCountIsReachedEvenWhenIterationsRunOut) {
  const EmNGnetData d = switched2dData(2000, 0.05, 21);
  EmNGnetSpec spec;
  spec.units = 7;
  spec.initial_units = 1;
  spec.max_iterations = 3;
  const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(22));
  EXPECT_EQ(r.bfs.size(), 7u);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(r.weight.size(), 7);
  EXPECT_NEAR(r.weight.sum(), 2000.0, 1e-6);
  EXPECT_NEAR(r.log_likelihood.back(), directLogLikelihood(r, d), 1e-9 * std::abs(r.log_likelihood.back()));
}

TEST(EmNGnet, SameSeedSameResult) {
  const EmNGnetData d = switched2dData(1500, 0.05, 14);
  EmNGnetSpec spec;
  spec.units = 5;
  spec.initial_units = 2;
  const EmNGnetResult a = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(15));
  const EmNGnetResult b = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(15));
  const EmNGnetResult c = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(16));
  ASSERT_EQ(a.bfs.size(), b.bfs.size());
  EXPECT_EQ(a.log_likelihood, b.log_likelihood);
  EXPECT_EQ(a.phase_begin, b.phase_begin);
  EXPECT_EQ(a.divisions, b.divisions);
  EXPECT_EQ(a.deletions, b.deletions);
  for (std::size_t k = 0; k < a.bfs.size(); ++k) {
    EXPECT_EQ(a.bfs[k].mu, b.bfs[k].mu);
    EXPECT_EQ(a.bfs[k].sigma, b.bfs[k].sigma);
    EXPECT_EQ(a.W[k], b.W[k]);
  }
  EXPECT_EQ(a.sigma2, b.sigma2);
  EXPECT_NE(a.log_likelihood, c.log_likelihood);
}

TEST(EmNGnet, PredictIsEq29WithNGnetFeatures) {
  const EmNGnetData d = switched2dData(1500, 0.05, 17);
  EmNGnetSpec spec;
  spec.units = 5;
  const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(18));
  const skygraph::bf::NGnet net(r.bfs);  // the BFs are valid eq. 2.4 BFs
  Eigen::VectorXd phi;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < 50; ++i) {
    const Eigen::VectorXd x = d.x.row(i).transpose() * 1.5;
    const Eigen::VectorXd u = d.u.row(i).transpose();
    net.features(x, phi);
    Eigen::VectorXd xt(4);
    xt << x, u, 1.0;
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(2);
    for (std::size_t k = 0; k < r.W.size(); ++k) expected += phi(static_cast<Eigen::Index>(k)) * (r.W[k] * xt);
    worst = std::max(worst, (skygraph::bf::predict(r, x, u) - expected).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);  // measured 4.4e-16
  // Far away every G underflows; predict still blends finitely.
  EXPECT_TRUE(skygraph::bf::predict(r, Eigen::Vector2d(1e3, -1e3), Eigen::VectorXd::Zero(1)).allFinite());
  EXPECT_THROW(skygraph::bf::predict(r, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  EXPECT_THROW(skygraph::bf::predict(r, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(0)),
               std::invalid_argument);
}

// What the reader of a BF file and NGnet demand of every covariance, and the bound the spec
// promises: symmetric, positive definite, condition <= max_condition / constant_spread^2.
void expectUsableBfs(const EmNGnetResult& r, const EmNGnetSpec& spec, const std::string& what) {
  EXPECT_TRUE(skygraph::bf::validate(r.bfs).empty()) << what << ": " << skygraph::bf::validate(r.bfs).front();
  const double bound = spec.max_condition / (spec.constant_spread * spec.constant_spread);
  for (std::size_t k = 0; k < r.bfs.size(); ++k) {
    const Eigen::MatrixXd& s = r.bfs[k].sigma;
    EXPECT_EQ(s, s.transpose()) << what << ", BF " << k;
    const Eigen::VectorXd e =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s, Eigen::EigenvaluesOnly).eigenvalues();
    EXPECT_GT(e.minCoeff(), 0.0) << what << ", BF " << k;
    EXPECT_LE(e.maxCoeff() / e.minCoeff(), bound * (1 + 1e-9)) << what << ", BF " << k;
  }
}

// Smallest eigenvalue of a BF's covariance in units of the data's per-dimension spread `sd`.
double smallestStandardized(const skygraph::bf::Gaussian& g, const Eigen::VectorXd& sd) {
  const Eigen::MatrixXd s = sd.cwiseInverse().asDiagonal() * g.sigma * sd.cwiseInverse().asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

Eigen::VectorXd columnSpread(const Eigen::MatrixXd& m) {
  const Eigen::RowVectorXd mean = m.colwise().mean();
  return (m.rowwise() - mean).array().square().colwise().mean().sqrt().transpose();
}

// x on the plane x_3 = x_1 - 2 x_2 in 3-D, as the humanoid's quaternion lies on its unit sphere;
// y = a piecewise linear function of x_1.
EmNGnetData onAPlane(int n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> ux(-1.0, 1.0);
  EmNGnetData d;
  d.x.resize(n, 3);
  d.y.resize(n, 1);
  for (int i = 0; i < n; ++i) {
    const double a = ux(g), b = ux(g);
    d.x.row(i) << a, b, a - 2.0 * b;
    d.y(i, 0) = a < 0 ? -a : 2.0 * a;
  }
  return d;
}

TEST(EmNGnet, DataOnASubspaceGivesPositiveDefiniteCovariancesWhateverTheWeight) {
  // Before the floor, Sigma = (S + ridge I) / w: the plane's normal got ridge / w, 5e-10 of the
  // data's variance for one unit over 20000 samples, and less the heavier the unit.
  EmNGnetSpec spec;
  spec.units = 1;
  std::vector<double> floors;
  for (int n : {500, 20000}) {
    const EmNGnetData d = onAPlane(n, 31);
    const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(32));
    expectUsableBfs(r, spec, "n = " + std::to_string(n));
    floors.push_back(smallestStandardized(r.bfs[0], columnSpread(d.x)));
    EXPECT_GE(floors.back(), spec.covariance_floor * (1 - 1e-9)) << "n = " << n;
  }
  // The floor is a property of the data's shape, not of how many samples the unit holds.
  // Measured: 1.00e-4 for both (ratio 1.0045: the floor, or the condition bound just above
  // it); before, ridge / w: 2e-8 and 5e-10.
  EXPECT_NEAR(floors[0] / floors[1], 1.0, 0.05);
  // Several units on the plane, with divisions.
  EmNGnetSpec many;
  many.units = 6;
  many.initial_units = 2;
  const EmNGnetData d = onAPlane(6000, 33);
  const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, many, uniformFrom(34));
  ASSERT_EQ(r.bfs.size(), 6u);
  expectUsableBfs(r, many, "6 units");
  const Eigen::VectorXd sd = columnSpread(d.x);
  for (const auto& g : r.bfs) EXPECT_GE(smallestStandardized(g, sd), many.covariance_floor * (1 - 1e-9));
  EXPECT_LE(worstPhaseDecrease(r), 1e-9);  // the floored M-step is still an exact EM step
}

// x_1 spread over [0, 1e4] and x_2 constant (exactly, or up to noise of 1e-12, like the lateral
// motion of a robot that moves in its sagittal plane).
EmNGnetData withAConstantDimension(int n, double noise, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> ux(0.0, 1e4);
  std::normal_distribution<double> nz(0.0, 1.0);
  EmNGnetData d;
  d.x.resize(n, 2);
  d.y.resize(n, 1);
  for (int i = 0; i < n; ++i) {
    const double a = ux(g);
    d.x.row(i) << a, 0.3 + noise * nz(g);
    d.y(i, 0) = std::sin(a * 1e-3);
  }
  return d;
}

TEST(EmNGnet, AConstantDimensionGivesPositiveDefiniteCovariances) {
  // Before: the exactly constant dimension was standardized by 1 (its variance floor ridge / w
  // against 3e5 along x_1) and the near-constant one by its own 1e-12 (its variance back in the
  // caller's units ~1e-25): both singular (measured eigenvalue ratios 1e-42 and 1e-30).
  // Now: condition 1.3e9 for both.
  for (double noise : {0.0, 1e-12}) {
    const EmNGnetData d = withAConstantDimension(4000, noise, 41);
    EmNGnetSpec spec;
    spec.units = 4;
    spec.initial_units = 2;
    const EmNGnetResult r = skygraph::bf::trainEmNGnet(d, spec, uniformFrom(42));
    ASSERT_EQ(r.bfs.size(), 4u);
    const std::string what = "noise " + std::to_string(noise);
    expectUsableBfs(r, spec, what);
    // Flat along x_2: the BFs are at least 1% of constant_spread times x_1's spread wide there,
    // far wider than the dimension's own spread, so they do not resolve its noise.
    const double sd1 = columnSpread(d.x)(0);
    for (const auto& g : r.bfs)
      EXPECT_GE(std::sqrt(g.sigma(1, 1)), 0.01 * spec.constant_spread * sd1 * (1 - 1e-9)) << what;
    EXPECT_LE(worstPhaseDecrease(r), 1e-9) << what;
    // And the fit is as good as before. Measured RMSE 0.0968 for both (before: 0.0993 and
    // 0.0972, with singular covariances).
    EXPECT_LT(rmse(r, d), 0.15) << what;
  }
}

TEST(EmNGnet, BadInputsThrowNamingTheProblem) {
  const EmNGnetData good = switched2dData(200, 0.05, 19);
  EmNGnetSpec spec;
  spec.units = 2;
  const UniformSource uniform = uniformFrom(20);
  auto train = [&](const EmNGnetData& d, const EmNGnetSpec& s) {
    return thrownMessage([&] { skygraph::bf::trainEmNGnet(d, s, uniform); });
  };
  EXPECT_NE(train(EmNGnetData{}, spec).find("empty"), std::string::npos);
  EmNGnetData rows = good;
  rows.y.conservativeResize(199, Eigen::NoChange);
  EXPECT_NE(train(rows, spec).find("row counts differ"), std::string::npos);
  EmNGnetData urows = good;
  urows.u.conservativeResize(150, Eigen::NoChange);
  EXPECT_NE(train(urows, spec).find("u has 150"), std::string::npos);
  EmNGnetData nan = good;
  nan.y(17, 1) = std::numeric_limits<double>::quiet_NaN();
  const std::string nan_msg = train(nan, spec);
  EXPECT_NE(nan_msg.find("y has a non-finite value at row 17, column 1"), std::string::npos)
      << nan_msg;
  EmNGnetData inf = good;
  inf.x(3, 0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(train(inf, spec).find("x has a non-finite"), std::string::npos);
  EmNGnetSpec zero = spec;
  zero.units = 0;
  EXPECT_NE(train(good, zero).find("units must be >= 1"), std::string::npos);
  EmNGnetSpec many = spec;
  many.units = 60;  // 60 * (2 + 1 + 1) = 240 > 200 samples
  EXPECT_NE(train(good, many).find("too few samples"), std::string::npos);
  EmNGnetSpec initial = spec;
  initial.initial_units = 3;
  EXPECT_NE(train(good, initial).find("initial_units"), std::string::npos);
  EmNGnetSpec ridge = spec;
  ridge.ridge = 0.0;
  EXPECT_NE(train(good, ridge).find("ridge"), std::string::npos);
  EmNGnetSpec floor = spec;
  floor.covariance_floor = 0.0;
  EXPECT_NE(train(good, floor).find("covariance_floor"), std::string::npos);
  EmNGnetSpec condition = spec;
  condition.max_condition = 0.5;
  EXPECT_NE(train(good, condition).find("max_condition"), std::string::npos);
  EmNGnetSpec spread = spec;
  spread.constant_spread = 0.0;
  EXPECT_NE(train(good, spread).find("constant_spread"), std::string::npos);
  EXPECT_NE(thrownMessage([&] { skygraph::bf::trainEmNGnet(good, spec, UniformSource{}); })
                .find("uniform"),
            std::string::npos);
}

}  // namespace
