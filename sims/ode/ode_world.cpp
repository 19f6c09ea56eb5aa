#include "sims/ode/ode_world.h"

#include <mutex>

namespace skygraph::ode {

void initThread() {
  static std::once_flag flag;
  std::call_once(flag, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
}

World createWorld(double gravity, double cfm, int quick_step_iterations) {
  World w;
  w.world = dWorldCreate();
  w.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(w.world, dThreadingImplementationGetFunctions(w.threading),
                                       w.threading);
  dWorldSetGravity(w.world, 0, 0, -gravity);
  dWorldSetCFM(w.world, cfm);
  dWorldSetQuickStepNumIterations(w.world, quick_step_iterations);
  return w;
}

void destroyWorld(World& w) {
  if (!w.world) return;
  dWorldSetStepThreadingImplementation(w.world, nullptr, nullptr);
  dWorldDestroy(w.world);
  dThreadingFreeImplementation(w.threading);
  w = {};
}

}  // namespace skygraph::ode
