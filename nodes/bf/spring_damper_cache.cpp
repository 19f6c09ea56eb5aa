#include "nodes/bf/spring_damper_cache.h"

#include <atomic>
#include <deque>
#include <mutex>
#include <utility>
#include <vector>

namespace skygraph::bf {
namespace {

// 600 centers in 7-D are 34 KB: eight results are little to keep.
constexpr std::size_t kKept = 8;

// Every input of springDamperRelax, in a fixed order; equal keys give equal results.
std::vector<double> keyOf(const SpringDamperSpec& s, const Eigen::MatrixXd& start) {
  std::vector<double> k = {double(s.count), s.initial_radius, s.spring, s.margin,
                           s.radius_force, s.radius_damping, s.sphere_damping, s.radius_mass,
                           s.sphere_mass, s.time_step, double(s.max_iterations), s.tolerance};
  k.insert(k.end(), s.min.data(), s.min.data() + s.min.size());
  k.insert(k.end(), s.max.data(), s.max.data() + s.max.size());
  k.insert(k.end(), start.data(), start.data() + start.size());
  return k;
}

struct Cache {
  std::mutex mutex;
  std::deque<std::pair<std::vector<double>, SpringDamperResult>> entries;  // newest first
};

Cache& cache() {
  static Cache c;
  return c;
}

std::atomic<long> relaxations{0};

}  // namespace

SpringDamperResult cachedSpringDamperAllocation(const SpringDamperSpec& spec,
                                                const UniformSource& uniform,
                                                const CancelCheck& cancelled) {
  const Eigen::MatrixXd start = springDamperStart(spec, uniform);
  std::vector<double> key = keyOf(spec, start);
  Cache& c = cache();
  {
    std::lock_guard lock(c.mutex);
    for (const auto& [k, result] : c.entries)
      if (k == key) return result;
  }
  ++relaxations;
  SpringDamperResult result = springDamperRelax(spec, start, cancelled);
  std::lock_guard lock(c.mutex);
  c.entries.emplace_front(std::move(key), result);
  if (c.entries.size() > kKept) c.entries.pop_back();
  return result;
}

long springDamperRelaxations() { return relaxations.load(); }

}  // namespace skygraph::bf
