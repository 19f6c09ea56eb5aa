// Long work in a module's reset (a BF allocation takes seconds) asks whether to give up: the app
// prepares a graph on its engine thread and sets a check there, so that closing the graph or
// opening another does not wait for the work. Where no check is set (the CLI, sweeps, tests of
// modules) nothing is ever cancelled.
#pragma once

#include <functional>

namespace skygraph {

// For the calling thread; an empty function removes the check.
void setCancelCheck(std::function<bool()> check);

// The calling thread's check, or false without one.
bool cancelRequested();

}  // namespace skygraph
