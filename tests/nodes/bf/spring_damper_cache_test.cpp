#include "nodes/bf/spring_damper_cache.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace skygraph::bf {
namespace {

// A source that counts its draws, so a test sees the stream left where the uncached call leaves it.
struct CountingSource {
  std::shared_ptr<std::mt19937> engine;
  std::shared_ptr<long> draws = std::make_shared<long>(0);
  explicit CountingSource(unsigned seed) : engine(std::make_shared<std::mt19937>(seed)) {}
  UniformSource source() const {
    return [e = engine, d = draws] {
      ++*d;
      return std::uniform_real_distribution<double>(0.0, 1.0)(*e);
    };
  }
};

SpringDamperSpec box(int count) {
  SpringDamperSpec s;
  s.count = count;
  s.min = Eigen::Vector3d(-1, -1, 0.5);
  s.max = Eigen::Vector3d(1, 2, 0.5);
  s.max_iterations = 3000;
  return s;
}

void expectSame(const SpringDamperResult& a, const SpringDamperResult& b) {
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.converged, b.converged);
  ASSERT_EQ(a.centers.size(), b.centers.size());
  for (std::size_t i = 0; i < a.centers.size(); ++i) EXPECT_EQ(a.centers[i], b.centers[i]);
}

TEST(SpringDamperCache, ASecondAllocationOfTheSameStartIsTheFirstsResultWithoutRelaxing) {
  const SpringDamperSpec s = box(40);
  CountingSource plain(7), first(7), second(7);
  const SpringDamperResult expected = springDamperAllocation(s, plain.source());
  const long before = springDamperRelaxations();
  const SpringDamperResult a = cachedSpringDamperAllocation(s, first.source());
  EXPECT_EQ(springDamperRelaxations(), before + 1);
  const SpringDamperResult b = cachedSpringDamperAllocation(s, second.source());
  EXPECT_EQ(springDamperRelaxations(), before + 1);  // from the cache
  expectSame(a, expected);
  expectSame(b, expected);
  // The random stream moved on exactly as without the cache (K x D draws).
  EXPECT_EQ(*first.draws, 40 * 3);
  EXPECT_EQ(*second.draws, *plain.draws);
  EXPECT_EQ((*first.engine)(), (*plain.engine)());
}

TEST(SpringDamperCache, AnotherSeedOrSpecIsAllocatedAfresh) {
  const SpringDamperSpec s = box(30);
  CountingSource a(11), b(12);
  cachedSpringDamperAllocation(s, a.source());
  const long before = springDamperRelaxations();
  const SpringDamperResult other_seed = cachedSpringDamperAllocation(s, b.source());
  EXPECT_EQ(springDamperRelaxations(), before + 1);
  CountingSource b_again(12), plain(12);
  expectSame(other_seed, springDamperAllocation(s, plain.source()));
  SpringDamperSpec stiffer = s;
  stiffer.spring = 2.0;
  const SpringDamperResult other_spec = cachedSpringDamperAllocation(stiffer, b_again.source());
  EXPECT_EQ(springDamperRelaxations(), before + 2);
  CountingSource plain2(12);
  expectSame(other_spec, springDamperAllocation(stiffer, plain2.source()));
}

TEST(SpringDamperCache, ACancelledAllocationThrowsAndIsNotKept) {
  SpringDamperSpec s = box(50);
  s.tolerance = 1e-9;  // far from converging within the polls below
  s.max_iterations = 5000;
  int polls = 0;
  const CancelCheck cancel_on_third = [&] { return ++polls >= 3; };
  CountingSource first(21);
  EXPECT_THROW(cachedSpringDamperAllocation(s, first.source(), cancel_on_third),
               AllocationCancelled);
  EXPECT_EQ(polls, 3);  // polled every few iterations, and given up at once
  // Not kept: the same start relaxes again, to the uncached result.
  const long before = springDamperRelaxations();
  CountingSource second(21), plain(21);
  expectSame(cachedSpringDamperAllocation(s, second.source()),
             springDamperAllocation(s, plain.source()));
  EXPECT_EQ(springDamperRelaxations(), before + 1);
}

}  // namespace
}  // namespace skygraph::bf
