// Chapter 5's models against numbers computed by hand (tests/nodes/model/hand_values.py prints
// them): algorithm 4 on two BFs, eq. 5.6, the Simple model's update, eq. 5.9 on three sources.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "nodes/model/feature_dynamics.h"
#include "nodes/model/model_files.h"
#include "nodes/model/reward_model.h"
#include "tests/support/test_registry.h"

namespace skygraph {
namespace {

// Two 1-D BFs at -1 and 1 with variance 1: phi_1(x) = 1 / (1 + e^{2x}), phi_2 = 1 - phi_1.
bf::NGnet twoBfs() {
  bf::Gaussian a{Eigen::VectorXd::Constant(1, -1.0), Eigen::MatrixXd::Identity(1, 1)};
  bf::Gaussian b{Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Identity(1, 1)};
  return bf::NGnet({a, b});
}

Eigen::VectorXd phiOf(const bf::NGnet& net, double x) {
  Eigen::VectorXd phi;
  net.features(Eigen::VectorXd::Constant(1, x), phi);
  return phi;
}

Eigen::VectorXd one(double v) { return Eigen::VectorXd::Constant(1, v); }

TEST(MixFS, TwoUpdatesOfAlgorithm4MatchTheHandComputation) {
  const bf::NGnet net = twoBfs();
  ASSERT_NEAR(phiOf(net, 0.2)[0], 1 / (1 + std::exp(0.4)), 1e-15);
  model::MixFSDynamics m(net, 1, true);
  // x = 0.2 -> 0.6, then x = -0.5 -> -0.1, alpha 0.5; the second update starts from the
  // first's nonzero A, B, d, dF.
  for (auto [x, xn] : {std::pair{0.2, 0.6}, std::pair{-0.5, -0.1}})
    m.update(one(x), phiOf(net, x), 0, one(xn), phiOf(net, xn), 0.5);
  const auto& p = m.parameters(0);
  EXPECT_NEAR(p.A(0, 0), 0.007719736952609572, 1e-15);
  EXPECT_NEAR(p.B(0, 0), 0.12745999441996542, 1e-15);
  EXPECT_NEAR(p.B(0, 1), 0.13710053167481542, 1e-15);
  EXPECT_NEAR(p.d[0], 0.26456052609478087, 1e-15);
  EXPECT_NEAR(p.dF(0, 0), -0.04291609531003161, 1e-15);
  EXPECT_NEAR(p.dF(0, 1), -0.05409072972539822, 1e-15);
  EXPECT_NEAR(p.dF(1, 0), 0.0429160953100316, 1e-15);
  EXPECT_NEAR(p.dF(1, 1), 0.05409072972539822, 1e-15);

  // Eq. 5.7 at x = 0.3.
  Eigen::VectorXd pred;
  m.predict(one(0.3), phiOf(net, 0.3), 0, pred);
  EXPECT_NEAR(pred[0], 0.1475070857316568, 1e-15);
  EXPECT_NEAR(pred[1], 0.8524929142683432, 1e-15);

  // Eq. 5.6: column i from the center mu_i and e_i.
  const Eigen::MatrixXd& f = m.transitionMatrix(0);
  EXPECT_NEAR(f(0, 0), 0.7311471436936278, 1e-15);
  EXPECT_NEAR(f(0, 1), 0.002227985398626252, 1e-15);
  EXPECT_NEAR(f(1, 0), 0.26885285630637223, 1e-15);
  EXPECT_NEAR(f(1, 1), 0.9977720146013738, 1e-15);
}

TEST(MixFS, FIsComputedOnlyWhenAskedAfterAChange) {
  const bf::NGnet net = twoBfs();
  model::MixFSDynamics m(net, 2, true);
  EXPECT_EQ(m.extractions(), 0);
  m.transitionMatrix(0);
  m.transitionMatrix(0);
  EXPECT_EQ(m.extractions(), 1);
  m.update(one(0.2), phiOf(net, 0.2), 1, one(0.6), phiOf(net, 0.6), 0.5);
  m.transitionMatrix(0);  // action 0 did not change
  EXPECT_EQ(m.extractions(), 1);
  m.transitionMatrix(1);
  m.transitionMatrix(1);
  EXPECT_EQ(m.extractions(), 2);
  for (int i = 0; i < 3; ++i)
    m.update(one(0.1 * i), phiOf(net, 0.1 * i), 1, one(0.2), phiOf(net, 0.2), 0.5);
  m.transitionMatrix(1);
  EXPECT_EQ(m.extractions(), 3) << "three updates, one extraction when planning asks";
}

TEST(MixFS, ReuseKeepsAAndDAndDropsWhatBelongsToTheBfs) {
  const bf::NGnet net = twoBfs();
  model::MixFSDynamics learned(net, 1, true);
  learned.update(one(0.2), phiOf(net, 0.2), 0, one(0.6), phiOf(net, 0.6), 0.5);
  model::MixFSDynamics m(net, 1, true);
  m.reuse({learned.parameters(0).A}, {learned.parameters(0).d});
  EXPECT_EQ(m.parameters(0).A, learned.parameters(0).A);
  EXPECT_EQ(m.parameters(0).d, learned.parameters(0).d);
  EXPECT_TRUE(m.parameters(0).B.isZero());
  EXPECT_TRUE(m.parameters(0).dF.isZero());
  EXPECT_THROW(m.reuse({Eigen::MatrixXd::Zero(2, 2)}, {Eigen::VectorXd::Zero(2)}),
               std::invalid_argument);
}

TEST(SimpleDynamics, TwoUpdatesMatchTheHandComputation) {
  const bf::NGnet net = twoBfs();
  model::SimpleDynamics m(2, 1, false);
  for (auto [x, xn] : {std::pair{0.2, 0.6}, std::pair{-0.5, -0.1}})
    m.update(Eigen::VectorXd(), phiOf(net, x), 0, Eigen::VectorXd(), phiOf(net, xn), 0.5);
  const Eigen::MatrixXd& f = m.learned(0);
  EXPECT_NEAR(f(0, 0), 0.22820397052789357, 1e-15);
  EXPECT_NEAR(f(0, 1), 0.13615535622908326, 1e-15);
  EXPECT_NEAR(f(1, 0), 0.2549341957137711, 1e-15);
  EXPECT_NEAR(f(1, 1), 0.2671077927662042, 1e-15);
  EXPECT_EQ(m.transitionMatrix(0), f) << "eq. 5.6 extracts eq. 5.1's F_a itself";
}

TEST(FeatureDynamics, TheConstraintClipsAndNormalizesColumns) {
  Eigen::MatrixXd f(3, 3);
  f << 0.5, -0.2, 0.1,  //
      0.9, 0.3, 0.2,    //
      0.4, 1.7, 0.3;
  model::constrainTransition(f);
  // Column 0 sums to 1.8 -> divided; column 1: -0.2 -> 0, 1.7 -> 1, sum 1.3 -> divided;
  // column 2 sums to 0.6 and stays.
  EXPECT_NEAR(f(0, 0), 0.5 / 1.8, 1e-15);
  EXPECT_NEAR(f(1, 0), 0.9 / 1.8, 1e-15);
  EXPECT_NEAR(f(2, 0), 0.4 / 1.8, 1e-15);
  EXPECT_EQ(f(0, 1), 0.0);
  EXPECT_NEAR(f(1, 1), 0.3 / 1.3, 1e-15);
  EXPECT_NEAR(f(2, 1), 1.0 / 1.3, 1e-15);
  EXPECT_EQ(f(0, 2), 0.1);
  EXPECT_EQ(f(2, 2), 0.3);
}

TEST(RewardModel, ThreeSourcesGiveTheLeastSquaresOfEq5_9) {
  const bf::NGnet net = twoBfs();
  Eigen::MatrixXd phi(3, 2);
  phi.row(0) = phiOf(net, -0.8).transpose();
  phi.row(1) = phiOf(net, 0.1).transpose();
  phi.row(2) = phiOf(net, 0.9).transpose();
  model::RewardModel r(2, 4);
  r.embedSources(phi, Eigen::Vector3d(1.0, -0.5, 0.25));
  for (int a = 0; a < 4; ++a) {
    EXPECT_NEAR(r.b(a)[0], 0.8793072938113821, 1e-13) << "action " << a;
    EXPECT_NEAR(r.b(a)[1], -0.3186396299914909, 1e-13) << "action " << a;
  }
  // One source, two BFs: the minimum-norm solution phi R / |phi|^2.
  model::RewardModel single(2, 1);
  single.embedSources(phiOf(net, 0.5).transpose(), Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_NEAR(single.b(0)[0], 0.8864601177081205, 1e-13);
  EXPECT_NEAR(single.b(0)[1], 2.4096484296196503, 1e-13);
  EXPECT_NEAR(single.predict(phiOf(net, 0.5), 0), 2.0, 1e-13);
}

TEST(RewardModel, UpdateIsLine14) {
  model::RewardModel r(2, 2);
  const Eigen::Vector2d phi(0.25, 0.75);
  r.update(phi, 1, 2.0, 0.5);  // error 2: b_1 += 0.5 * 2 * phi
  EXPECT_EQ(r.b(1), Eigen::Vector2d(0.25, 0.75));
  EXPECT_TRUE(r.b(0).isZero());
  r.update(phi, 1, 0.0, 0.5);  // error -(0.0625 + 0.5625) = -0.625
  EXPECT_NEAR(r.b(1)[0], 0.25 - 0.5 * 0.625 * 0.25, 1e-15);
  EXPECT_NEAR(r.b(1)[1], 0.75 - 0.5 * 0.625 * 0.75, 1e-15);
}

void writeText(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(RewardSources, APointOutsideTheStateSpaceIsRefusedWithItsPlace) {
  const auto dir = test::freshDir("reward-sources-bad");
  const Eigen::Vector2d lo(-1.5, -1.5), hi(1.5, 1.5);
  std::vector<model::RewardSource> s;
  std::string e;
  writeText(dir / "out.json",
            "{\"skygraph_reward_sources\": 1, \"sources\": [\n"
            "  {\"x\": [0.75, 0.0], \"reward\": 1},\n"
            "  {\"x\": [2.0, 0.0], \"reward\": -0.5}]}\n");
  EXPECT_FALSE(model::readRewardSources(dir / "out.json", lo, hi, s, e));
  EXPECT_NE(e.find("out.json:3:9: source 1: x = (2, 0) lies outside the state space (-1.5, "
                   "-1.5) to (1.5, 1.5)"),
            std::string::npos)
      << e;
  writeText(dir / "dim.json",
            "{\"skygraph_reward_sources\": 1, \"sources\": [{\"x\": [0.75], \"reward\": 1}]}");
  EXPECT_FALSE(model::readRewardSources(dir / "dim.json", lo, hi, s, e));
  EXPECT_NE(e.find("dim.json:1:50: source 0: x has 1 elements; the state has 2"),
            std::string::npos)
      << e;
  writeText(dir / "nan.json",
            "{\"skygraph_reward_sources\": 1, \"sources\": [{\"x\": [0, 0], \"reward\": \"a\"}]}");
  EXPECT_FALSE(model::readRewardSources(dir / "nan.json", lo, hi, s, e));
  EXPECT_NE(e.find("source 0: the reward must be a finite number"), std::string::npos) << e;
  writeText(dir / "broken.json", "{\"skygraph_reward_sources\": 1, \"sources\": [");
  EXPECT_FALSE(model::readRewardSources(dir / "broken.json", lo, hi, s, e));
  EXPECT_NE(e.find("broken.json:1:"), std::string::npos) << e;
  EXPECT_TRUE(s.empty());
  EXPECT_FALSE(model::readRewardSources(dir / "none.json", lo, hi, s, e));
  EXPECT_NE(e.find("none.json"), std::string::npos) << e;
}

TEST(ModelFile, ASavedMixFSModelIsReadBackForReuse) {
  const auto dir = test::freshDir("model-file");
  const bf::NGnet net = twoBfs();
  model::MixFSDynamics m(net, 1, true);
  m.update(one(0.2), phiOf(net, 0.2), 0, one(0.6), phiOf(net, 0.6), 0.5);
  writeText(dir / "m.json", model::mixfsFileText(m, "a line"));
  model::ReusedDynamics r;
  std::string e;
  ASSERT_TRUE(model::readReusedDynamics(dir / "m.json", r, e)) << e;
  EXPECT_EQ(r.state_dimension, 1);
  EXPECT_EQ(r.actions, 1);
  EXPECT_EQ(r.state, "a line");
  EXPECT_EQ(r.A[0], m.parameters(0).A);
  EXPECT_EQ(r.d[0], m.parameters(0).d);
  writeText(dir / "bad.json",
            "{\"skygraph_model\": 1, \"kind\": \"MixFS\", \"state_dimension\": 2, \"actions\": 1,\n"
            " \"A\": [[[1, 0], [0, 1]]], \"d\": [[0, 0, 0]]}");
  EXPECT_FALSE(model::readReusedDynamics(dir / "bad.json", r, e));
  EXPECT_NE(e.find("bad.json:2:33: d of action 0 must have 2 elements"), std::string::npos) << e;
  writeText(dir / "simple.json", "{\"skygraph_model\": 1, \"kind\": \"Simple\"}");
  EXPECT_FALSE(model::readReusedDynamics(dir / "simple.json", r, e));
  EXPECT_NE(e.find("simple.json:1:31: \"kind\" must be \"MixFS\""), std::string::npos) << e;
}

}  // namespace
}  // namespace skygraph
