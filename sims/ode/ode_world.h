// What every ODE robot of sims/ sets up the same way: ODE initialised once per process, and a
// world with a stepping "threading" object of its own. ODE's default is one object for the
// whole process; a world of its own lets two robots step in two threads (seeds run side by
// side) without corrupting it.
#pragma once

#include <ode/ode.h>

namespace skygraph::ode {

struct World {
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;
};

// dInitODE2 once, then this thread's ODE data (each thread that steps a world needs it).
void initThread();
// A world with gravity -g along z, the global CFM and quickstep's iteration count.
World createWorld(double gravity, double cfm, int quick_step_iterations);
void destroyWorld(World& w);

}  // namespace skygraph::ode
