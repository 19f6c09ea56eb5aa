// Reading a sweep's directory back: DIR/sweep.json holds the sweep file as it was run, so the
// summary, the report, skygraph-plot and the app know its conditions, seeds and claims without
// the sweep file itself.
#pragma once

#include <filesystem>
#include <string>

#include "engine/sweep/sweep_file.h"

namespace skygraph {

// Reads DIR/sweep.json into `sweep`. Returns an error naming the file (and, for a file that
// does not check, every problem as file:line:column), or empty.
std::string readSweepDirectory(const std::filesystem::path& dir, Sweep& sweep);

}  // namespace skygraph
