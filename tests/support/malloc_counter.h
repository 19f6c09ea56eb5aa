// Counts heap allocations while a piece of code runs: malloc is replaced for the whole program,
// handing every request on to glibc's own entry point. Eigen and operator new both end in malloc,
// so one counter sees them all. Include from exactly one file of a program (it defines malloc).
#pragma once

#include <atomic>
#include <cstdlib>

namespace skygraph::test {
inline std::atomic<bool> g_counting_mallocs{false};
inline std::atomic<long> g_mallocs{0};

// The heap allocations made while f() runs.
template <class F>
long mallocsDuring(F&& f) {
  g_mallocs = 0;
  g_counting_mallocs = true;
  f();
  g_counting_mallocs = false;
  return g_mallocs.load();
}
}  // namespace skygraph::test

extern "C" void* __libc_malloc(size_t size);
extern "C" void* malloc(size_t size) {
  if (skygraph::test::g_counting_mallocs.load(std::memory_order_relaxed))
    skygraph::test::g_mallocs.fetch_add(1);
  return __libc_malloc(size);
}
