#include "nodes/ls/ls_fusion.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace skygraph::ls {
namespace {

// A uniform draw that the test sets before each selection.
struct Draw {
  double u = 0.0;
  double operator()() const { return u; }
};

const ModelsAvailable kNoModels = [](const std::string&, const std::string&) { return false; };

std::vector<std::string> lineages(const std::vector<Behavior>& b) {
  std::vector<std::string> out;
  for (const auto& x : b) out.push_back(x.lineage);
  return out;
}

// Runs `n` episodes of constant R with the current behavior: its deviation rises at the first
// episode and then decays, so it converges (sigma / sigma_max falls below 0.2).
void runEpisodes(LsFusion& f, int n, double R) {
  for (int i = 0; i < n; ++i) f.endEpisode(R);
}

TEST(LsFusion, ScratchProposesOncePerCommandSpaceWithDefaultBfs) {
  LsFusion f({}, {{"3"}, {"5"}, {"16", true, false}}, {{"3", "5"}, {"3", "16"}});
  // X_16 has no default BFs: no scratch module there (section 6.5.1's footnote).
  EXPECT_EQ(lineages(f.propose("crawl", kNoModels)), (std::vector<std::string>{"S(3)", "S(5)"}));
  Draw d{0.2};  // two proposals of R_UCB 0, each at 1/2: 0.2 takes the first
  auto sel = f.select(0, "crawl", kNoModels, d);
  ASSERT_TRUE(sel.generated);
  EXPECT_EQ(f.current()->id, "B0");
  EXPECT_EQ(f.current()->lineage, "S(3)");
  EXPECT_NEAR(sel.probabilities[0], 0.5, 1e-12);
  // Only the selected proposal joins B; S(3) is not proposed twice.
  EXPECT_EQ(f.behaviors().size(), 1u);
  EXPECT_EQ(lineages(f.propose("crawl", kNoModels)), (std::vector<std::string>{"S(5)"}));
}

TEST(LsFusion, TransfersAreProposedOnlyFromAConvergedSourceAndCopyItsStatistics) {
  LsFusion f({}, {{"3"}, {"5"}, {"16", true, false}}, {{"3", "5"}, {"3", "16"}});
  Draw d{0.2};
  f.select(0, "crawl", kNoModels, d);  // B0 = S(3)
  runEpisodes(f, 3, 4.0);
  // After 3 episodes the deviation is still near its maximum: no transfer yet.
  EXPECT_FALSE(f.current()->stats.converged(0.2));
  EXPECT_EQ(lineages(f.propose("crawl", kNoModels)), (std::vector<std::string>{"S(5)"}));
  runEpisodes(f, 200, 4.0);
  ASSERT_TRUE(f.current()->stats.converged(0.2));
  const auto p = f.propose("crawl", kNoModels);
  // Spaces in order 3, 5, 16; in each: scratch, accelerating, freeing.
  EXPECT_EQ(lineages(p), (std::vector<std::string>{"S(3)->A", "S(5)", "S(3)->F(3->5)",
                                                   "S(3)->F(3->16)"}));
  EXPECT_EQ(p[0].ls, Strategy::accelerating);
  EXPECT_EQ(p[0].space, "3");
  EXPECT_EQ(p[0].src, "B0");
  EXPECT_DOUBLE_EQ(p[0].stats.mean, f.current()->stats.mean);  // section 6.4.1
  EXPECT_DOUBLE_EQ(p[0].stats.sigma_max, f.current()->stats.sigma_max);
  EXPECT_DOUBLE_EQ(p[1].stats.mean, 0.0);  // scratch starts at zero
  EXPECT_EQ(p[3].ls, Strategy::freeing);
  EXPECT_EQ(p[3].space, "16");
  EXPECT_EQ(p[3].episodes, 0);
}

TEST(LsFusion, TheSelectedTransferJoinsAndIsNotProposedAgainFromTheSameSource) {
  FusionParams params;
  params.tau_lsd0 = 0.0;  // greedy: the highest R_UCB wins
  LsFusion f(params, {{"3"}, {"5"}}, {{"3", "5"}});
  Draw d{0.0};
  f.select(0, "crawl", kNoModels, d);  // ties at 0: the first, S(3)
  runEpisodes(f, 200, 4.0);  // B0: mean 4, converged
  // Considered, spaces in order: B0 (4 + 2 sigma), A of B0 (B0's statistics), S(5) (0) and
  // F(3->5) of B0. The greedy tie among B0 and its two transfers falls to the first (draw 0).
  auto sel = f.select(10, "crawl", kNoModels, d);
  EXPECT_FALSE(sel.generated);
  EXPECT_EQ(sel.considered, (std::vector<std::string>{"B0", "new S(3)->A", "new S(5)",
                                                       "new S(3)->F(3->5)"}));
  EXPECT_NEAR(sel.probabilities[0], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(sel.probabilities[1], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(sel.probabilities[2], 0.0, 1e-12);
  // A draw in the last third takes the freeing.
  d.u = 0.9;
  sel = f.select(20, "crawl", kNoModels, d);
  ASSERT_TRUE(sel.generated);
  EXPECT_EQ(f.current()->id, "B1");
  EXPECT_EQ(f.current()->lineage, "S(3)->F(3->5)");
  EXPECT_EQ(f.current()->src, "B0");
  EXPECT_EQ(lineages(f.propose("crawl", kNoModels)),
            (std::vector<std::string>{"S(3)->A", "S(5)", "S(3)->F(3->5)->A"}));
}

TEST(LsFusion, TheLimitDropsTheLowestUpperBoundButNeverTheNewModule) {
  FusionParams params;
  params.max_behaviors = 2;
  params.accelerating = params.freeing = false;
  LsFusion f(params, {{"a"}, {"b"}, {"c"}}, {});
  Draw d{0.0};
  f.select(0, "t", kNoModels, d);  // B0 = S(a)
  runEpisodes(f, 5, 10.0);
  // Considered: B0 (high R_UCB), S(b), S(c) at 0. tau 20: a draw of 0.999 takes S(c).
  d.u = 0.999;
  auto sel = f.select(10, "t", kNoModels, d);
  ASSERT_TRUE(sel.generated);
  EXPECT_EQ(f.current()->lineage, "S(c)");  // B1
  runEpisodes(f, 5, -10.0);                  // B1: R_UCB below B0's
  // Now B0, B1 and the proposal S(b); taking S(b) makes three, over the limit of 2. The lowest
  // R_UCB other than the new one is B1's (mean -2.26, sigma 4.18: 6.1 against B0's 10.6).
  d.u = 0.999;
  sel = f.select(20, "t", kNoModels, d);
  ASSERT_TRUE(sel.generated);
  EXPECT_EQ(f.current()->id, "B2");
  EXPECT_EQ(sel.removed, (std::vector<std::string>{"B1"}));
  EXPECT_EQ(f.behaviors().size(), 2u);
  EXPECT_EQ(f.behaviors()[0].id, "B0");
  // With B1 gone, S(c) may be proposed again (the thesis forbids only a present duplicate).
  EXPECT_EQ(lineages(f.propose("t", kNoModels)), (std::vector<std::string>{"S(c)"}));
}

TEST(LsFusion, PlanningNeedsADiscreteSpaceAndModelsForTheTask) {
  SpacePair maze{"maze", false, true, true};
  LsFusion f({}, {maze}, {});
  EXPECT_TRUE(f.propose("middle", kNoModels).empty());  // no command space: no scratch either
  const ModelsAvailable models = [](const std::string& s, const std::string& t) {
    return s == "maze" && t == "middle";
  };
  EXPECT_EQ(lineages(f.propose("middle", models)), (std::vector<std::string>{"P(maze)"}));
  EXPECT_TRUE(f.propose("hard", models).empty());
  Draw d{0.0};
  EXPECT_THROW(f.select(0, "hard", models, d), std::runtime_error);
  f.select(0, "middle", models, d);
  EXPECT_EQ(f.current()->ls, Strategy::planning);
  // Behaviors of another task are not candidates: task "hard" starts empty again.
  EXPECT_THROW(f.select(10, "hard", models, d), std::runtime_error);
}

TEST(LsFusion, SelectionHappensAtTheFirstEpisodeAndEveryNLsBh) {
  LsFusion f({}, {{"3"}}, {});
  EXPECT_TRUE(f.selectsAt(7));  // nothing selected yet
  Draw d{0.0};
  f.select(7, "crawl", kNoModels, d);
  EXPECT_FALSE(f.selectsAt(8));
  EXPECT_TRUE(f.selectsAt(10));
  EXPECT_TRUE(f.supplementsAt(20));
  EXPECT_FALSE(f.supplementsAt(10));
}

TEST(LsFusion, BadParametersAndSpacesAreRefusedNamingThem) {
  FusionParams p;
  p.n_lsbh = 1;
  p.alpha_R = 0.0;
  p.max_behaviors = 21;
  const auto problems = checkParams(p);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("alpha_R"), std::string::npos);
  EXPECT_NE(problems[1].find("n_lsbh"), std::string::npos);
  EXPECT_NE(problems[2].find("max_behaviors"), std::string::npos);
  EXPECT_THROW(LsFusion(p, {{"3"}}, {}), std::invalid_argument);
  EXPECT_THROW(LsFusion({}, {{"3"}, {"3"}}, {}), std::invalid_argument);
  EXPECT_THROW(LsFusion({}, {{"3"}}, {{"3", "9"}}), std::invalid_argument);
  EXPECT_THROW(LsFusion({}, {{"3"}}, {{"3", "3"}}), std::invalid_argument);
  LsFusion f({}, {{"3"}}, {});
  EXPECT_THROW(f.endEpisode(1.0), std::logic_error);
}

}  // namespace
}  // namespace skygraph::ls
