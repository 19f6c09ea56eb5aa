// Spring-damper allocations kept for the rest of the process, so that a graph opened again gets
// its BFs at once: the app prepares a graph when it opens (to show its start), again when its
// run starts, and again when it is opened a second time; a 7-DoF allocation of 600 BFs takes
// seconds each time.
#pragma once

#include "nodes/bf/spring_damper.h"

namespace skygraph::bf {

// springDamperAllocation, looked up by the spec and the initial centers: the uniform draws are
// made either way, so the result and the state of the random stream after it are those of the
// uncached call. The last few distinct allocations are kept; thread-safe. A cancelled allocation
// (it throws AllocationCancelled) is not kept.
SpringDamperResult cachedSpringDamperAllocation(const SpringDamperSpec& spec,
                                                const UniformSource& uniform,
                                                const CancelCheck& cancelled = {});

// How many relaxations (cache misses) this process has run: for tests.
long springDamperRelaxations();

}  // namespace skygraph::bf
