// Something in Qt's start-up runs AVX code and leaves the upper halves of the YMM registers
// dirty. Until a vzeroupper, every SSE instruction after it pays a transition penalty: on this
// machine exp() went from 4 ns to 130 ns and a Maze2D run ran 4 times slower. New threads
// inherit the state, so the engine thread and the GUI thread each clear it once.
#pragma once

namespace skygraph::app {

inline void clearUpperVectorState() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx")) __asm__ volatile("vzeroupper" ::: "memory");
#endif
}

}  // namespace skygraph::app
